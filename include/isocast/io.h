// Readers and writers. Every reader throws InputError naming the file and the problem; none
// crashes on hostile input, and none holds a second copy of the voxels.
#pragma once

#include <cstddef>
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
  // Refuse, before allocating, a volume that needs more bytes than this (0: no limit).
  std::size_t memory_limit = 0;
};

// Picks the reader from the extension (.nrrd .nhdr .mhd .mha .nii .nii.gz .raw) or raw options.
Volume load_volume(const std::string& path, const LoadOptions& options = {});

Volume read_nrrd(const std::string& path, const LoadOptions& options = {});
Volume read_metaimage(const std::string& path, const LoadOptions& options = {});
Volume read_nifti(const std::string& path, const LoadOptions& options = {});
Volume read_raw(const std::string& path, const RawOptions& raw, const LoadOptions& options = {});

// NRRD with attached header; gzip encoding when `gzip`. Geometry written as RAS space directions.
void write_nrrd(const Volume& volume, const std::string& path, bool gzip = true);

void write_png(const std::string& path, const Image<Rgba8>& image);
// Float depth image; the format follows the extension: .pfm or .nrrd. Misses are +inf.
void write_depth(const std::string& path, const Image<float>& depth);
Image<float> read_depth(const std::string& path);  // for round-trip tests and tools

}  // namespace isocast
