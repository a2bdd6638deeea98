// Readers and writers. Every reader throws InputError naming the file and the problem; none
// crashes on hostile input, and none holds a second copy of the voxels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "isocast/image.h"
#include "isocast/volume.h"

namespace isocast {

// A headerless file: the user gives what a header would.
struct RawOptions {
  Dims dims{0, 0, 0};
  ScalarType type = ScalarType::UInt8;
  bool big_endian = false;
  std::size_t header_bytes = 0;  // bytes to skip before the voxels
  Vec3 spacing{1, 1, 1};
};

struct LoadOptions {
  std::optional<RawOptions> raw;  // set: read the file as raw, whatever its extension
  // Set: read only this box of voxels (a brick for distributed rendering,
  // isocast/distributed.h); the result is a brick Volume (Volume::window()) with the whole
  // volume's geometry, source and metadata, and its voxels are exactly those of the box in a
  // whole read. A box outside the volume is an InputError naming the file. Uncompressed data is
  // read by seeking to each row of the box (each slice, or once, where it spans whole rows or
  // slices), and only the bytes up to the box's last voxel must be in the file (headerless raw
  // files, and data placed at the end of its file, are still checked whole); a compressed stream
  // (NRRD gzip, MetaImage CompressedData, .nii.gz) is inflated from its start up to the box's last
  // byte and the rest discarded, so every rank inflates most of the file. DICOM decodes only the
  // files of the box's slices (a multi-frame file whole), then crops.
  std::optional<VoxelBox> region;
  // Refuse, before allocating, a volume that needs more bytes than this (of a region: its
  // bytes; DICOM: those of the slices it decodes). 0: the machine's physical memory
  // (default_memory_limit()); SIZE_MAX: no limit.
  std::size_t memory_limit = 0;
  // Called as a reader of many files (a DICOM folder) goes, for a progress display: `done` of
  // `total` files read so far, headers and then slices (a series of N files counts 2N), and
  // what it reads now, e.g. "slice 12/300". May be empty.
  std::function<void(std::size_t done, std::size_t total, const std::string& what)> progress;
  // The time step to read of a file that holds several (a 4-D NIfTI or NRRD, a DICOM series
  // whose images carry temporal positions), from 0. A step the file does not have (any but 0
  // of a 3-D file) is an InputError naming the file and its steps.
  std::int64_t time_step = 0;
};

// What a volume file's header says, without reading its voxels: one time step's grid, the type
// the reader returns (after rescaling), the geometry and the number of steps. A DICOM series
// has no header apart from its slices: read_volume_header reads them all (not their pixels).
struct VolumeHeader {
  Dims dims{0, 0, 0};
  ScalarType type = ScalarType::UInt8;
  Geometry geometry;
  std::int64_t time_steps = 1;
  double time_spacing = 0;  // the file's time between steps (its unit), 0 when it gives none
  std::size_t step_bytes() const { return std::size_t(dims[0] * dims[1] * dims[2]) * scalar_size(type); }
};
VolumeHeader read_volume_header(const std::string& path, const LoadOptions& options = {});

// The memory limit when LoadOptions gives none: the machine's physical memory (MemTotal in
// /proc/meminfo, else sysconf), or SIZE_MAX when neither can be read.
std::size_t default_memory_limit();

// Picks the reader from the extension (.nrrd .nhdr .mhd .mha .nii .nii.gz .raw .dcm) or raw
// options; a folder, or a file with the DICOM "DICM" marker, is read as DICOM.
Volume load_volume(const std::string& path, const LoadOptions& options = {});

Volume read_nrrd(const std::string& path, const LoadOptions& options = {});
Volume read_metaimage(const std::string& path, const LoadOptions& options = {});
Volume read_nifti(const std::string& path, const LoadOptions& options = {});
Volume read_raw(const std::string& path, const RawOptions& raw, const LoadOptions& options = {});
// DICOM through GDCM: `path` is a folder holding one series (one file per slice; other files
// that are not DICOM are ignored), or one file (a single slice or a multi-frame image). Slices
// are sorted by position along the slice normal; the rescale slope and intercept are applied
// (result int16 when exact, else float32; the stored type when there is no rescale). Throws
// InputError for a folder of several series (naming their SeriesInstanceUIDs), unevenly spaced
// slices (a missing slice), colour images and anything GDCM cannot decode. Fills
// Volume::metadata with "dicom.series_uid", "dicom.series_description", "dicom.modality", ...
Volume read_dicom(const std::string& path, const LoadOptions& options = {});

// NRRD with attached header; gzip encoding when `gzip`. Geometry written as RAS space directions.
void write_nrrd(const Volume& volume, const std::string& path, bool gzip = true);

void write_png(const std::string& path, const Image<Rgba8>& image);
// JPEG (libjpeg-turbo), 8-bit RGB: the alpha channel is dropped. `quality` 1..100.
void write_jpeg(const std::string& path, const Image<Rgba8>& image, int quality = 92);
enum class ImageFormat { Png, Jpeg };
// The format `path`'s extension names (.png; .jpg or .jpeg, any case); InputError naming the
// path and the formats there are for any other.
ImageFormat image_format(const std::string& path);
// write_png or write_jpeg, by image_format(path): every image the CLI writes goes through it.
void write_image(const std::string& path, const Image<Rgba8>& image);
Image<Rgba8> read_png(const std::string& path);  // any PNG, as 8-bit RGBA
// Float depth image; the format follows the extension: .pfm or .nrrd. Misses are +inf.
void write_depth(const std::string& path, const Image<float>& depth);
Image<float> read_depth(const std::string& path);  // for round-trip tests and tools

}  // namespace isocast
