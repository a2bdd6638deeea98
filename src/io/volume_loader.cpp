// load_volume: picks the reader from the file's extension (or DICOM marker), or raw options.
#include <filesystem>
#include <system_error>

#include "io/file_util.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

namespace {

// DICOM Part 10 files carry "DICM" after a 128-byte preamble, whatever their name.
bool has_dicom_magic(const std::string& path) {
  const std::string prefix = detail::read_prefix(path, 132);
  return prefix.size() == 132 && prefix.compare(128, 4, "DICM") == 0;
}

}  // namespace

Volume load_volume(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  if (!options.raw && std::filesystem::is_directory(path, ec)) return read_dicom(path, options);
  detail::require_file(path);
  if (options.raw) return read_raw(path, *options.raw, options);
  const std::string name = detail::to_lower(std::filesystem::path(path).filename().string());
  const auto has = [&](const std::string& ext) {
    return name.size() > ext.size() && name.ends_with(ext);
  };
  if (has(".nrrd") || has(".nhdr")) return read_nrrd(path, options);
  if (has(".mha") || has(".mhd")) return read_metaimage(path, options);
  if (has(".nii") || has(".nii.gz")) return read_nifti(path, options);
  if (has(".dcm") || has(".dicom") || has_dicom_magic(path)) return read_dicom(path, options);
  if (has(".raw"))
    throw_file_error(path,
                     "a raw file has no header: give its dimensions and type (RawOptions; "
                     "--raw-dims and --raw-type on the command line)");
  throw_file_error(path,
                   "unknown file extension (expected .nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz, "
                   ".dcm or a DICOM folder, or raw options for a headerless file)");
}

}  // namespace isocast
