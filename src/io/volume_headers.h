// Internal to the I/O layer: each format's header as a VolumeHeader (io.h), without its voxels,
// for read_volume_header and the series of files (isocast/series.h).
#pragma once

#include <optional>
#include <string>

#include "isocast/io.h"

namespace isocast::detail {

struct NrrdHeader;

enum class Format { Dicom, Raw, Nrrd, MetaImage, Nifti };
const char* format_name(Format format);  // "DICOM", "raw", "NRRD", "MetaImage", "NIfTI"

// The format a file name's extension names (.nrrd .nhdr .mha .mhd .nii .nii.gz .dcm .dicom
// .raw, any case), or none.
std::optional<Format> format_of_name(const std::string& path);

// Whether load_volume reads `path` as DICOM (a folder, .dcm, or the DICM marker).
bool reads_as_dicom(const std::string& path, const LoadOptions& options);

// A DICOM series' header, from its first step as read_dicom returned it.
VolumeHeader dicom_header(const Volume& first_step);

VolumeHeader read_nifti_header(const std::string& path);
VolumeHeader read_metaimage_header(const std::string& path);
// The NRRD header's space axes and time axis; refuses other layouts, naming the axis.
VolumeHeader read_nrrd_volume_header(const std::string& path, const NrrdHeader& header);

}  // namespace isocast::detail
