// load_volume and read_volume_header: pick the reader from the file's extension (or DICOM
// marker), or raw options.
#include <filesystem>
#include <optional>
#include <system_error>

#include "io/file_util.h"
#include "io/nrrd_header.h"
#include "io/volume_headers.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

namespace {

// DICOM Part 10 files carry "DICM" after a 128-byte preamble, whatever their name.
bool has_dicom_magic(const std::string& path) {
  const std::string prefix = detail::read_prefix(path, 132);
  return prefix.size() == 132 && prefix.compare(128, 4, "DICM") == 0;
}

using detail::Format;

// The reader for `path`: raw options, a folder (DICOM), or the extension, else the DICOM marker.
Format format_of(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  if (!options.raw && std::filesystem::is_directory(path, ec)) return Format::Dicom;
  detail::require_file(path);
  if (options.raw) return Format::Raw;
  const std::optional<Format> named = detail::format_of_name(path);
  if (named == Format::Raw)
    throw_file_error(path,
                     "a raw file has no header: give its dimensions and type (RawOptions; "
                     "--raw-dims and --raw-type on the command line)");
  if (named) return *named;
  if (has_dicom_magic(path)) return Format::Dicom;
  throw_file_error(path,
                   "unknown file extension (expected .nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz, "
                   ".dcm or a DICOM folder, or raw options for a headerless file)");
}

}  // namespace

const char* detail::format_name(Format format) {
  switch (format) {
    case Format::Dicom:
      return "DICOM";
    case Format::Raw:
      return "raw";
    case Format::Nrrd:
      return "NRRD";
    case Format::MetaImage:
      return "MetaImage";
    case Format::Nifti:
      return "NIfTI";
  }
  return "?";
}

std::optional<Format> detail::format_of_name(const std::string& path) {
  const std::string name = detail::to_lower(std::filesystem::path(path).filename().string());
  const auto has = [&](const char* ext) {
    const std::string e = ext;
    return name.size() > e.size() && name.ends_with(e);
  };
  if (has(".nrrd") || has(".nhdr")) return Format::Nrrd;
  if (has(".mha") || has(".mhd")) return Format::MetaImage;
  if (has(".nii") || has(".nii.gz")) return Format::Nifti;
  if (has(".dcm") || has(".dicom")) return Format::Dicom;
  if (has(".raw")) return Format::Raw;
  return std::nullopt;
}

bool detail::reads_as_dicom(const std::string& path, const LoadOptions& options) {
  return format_of(path, options) == Format::Dicom;
}

Volume load_volume(const std::string& path, const LoadOptions& options) {
  switch (format_of(path, options)) {
    case Format::Dicom:
      return read_dicom(path, options);
    case Format::Raw:
      return read_raw(path, *options.raw, options);
    case Format::Nrrd:
      return read_nrrd(path, options);
    case Format::MetaImage:
      return read_metaimage(path, options);
    case Format::Nifti:
      return read_nifti(path, options);
  }
  return {};
}

VolumeHeader detail::dicom_header(const Volume& v) {
  VolumeHeader h{v.dims(), v.type(), v.geometry()};
  const auto steps = v.metadata.find("dicom.time_steps");
  if (steps != v.metadata.end()) h.time_steps = std::stoll(steps->second);
  return h;
}

VolumeHeader read_volume_header(const std::string& path, const LoadOptions& options) {
  VolumeHeader h;
  switch (format_of(path, options)) {
    case Format::Nrrd:
      h = detail::read_nrrd_volume_header(path, detail::read_nrrd_header(path));
      break;
    case Format::MetaImage:
      h = detail::read_metaimage_header(path);
      break;
    case Format::Nifti:
      h = detail::read_nifti_header(path);
      break;
    case Format::Raw:
      h.dims = options.raw->dims;
      h.type = options.raw->type;
      h.geometry.spacing = options.raw->spacing;
      break;
    case Format::Dicom: {
      LoadOptions first = options;
      first.time_step = 0;
      return detail::dicom_header(read_dicom(path, first));
    }
  }
  Volume::checked_byte_size(h.dims, h.type, path);
  Volume check;  // the geometry's own checks (positive spacing, a non-singular direction)
  check.source = path;
  check.set_geometry(h.geometry);
  return h;
}

}  // namespace isocast
