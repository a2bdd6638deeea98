// Float depth images: PFM (greyscale "Pf", rows bottom to top as the format has them) and 2-D
// float NRRD. Misses are +inf, which both formats store as is.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string_view>
#include <vector>

#include "io/file_util.h"
#include "io/nrrd_header.h"
#include "io/voxel_data.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

namespace {

enum class DepthFormat { Pfm, Nrrd };

DepthFormat depth_format(const std::string& path) {
  const std::string ext = detail::to_lower(std::filesystem::path(path).extension().string());
  if (ext == ".pfm") return DepthFormat::Pfm;
  if (ext == ".nrrd") return DepthFormat::Nrrd;
  throw_file_error(path, "unknown depth image extension (expected .pfm or .nrrd)");
}

// Reads w*h floats laid out as `layout` says into a new image, rows in file order.
Image<float> read_floats(const std::string& path, std::int64_t w, std::int64_t h,
                         const detail::DataLayout& layout) {
  const std::size_t bytes = Volume::checked_byte_size({w, h, 1}, ScalarType::Float32, path);
  if (w > INT32_MAX || h > INT32_MAX) throw_file_error(path, "image dimensions are too large");
  detail::File in = detail::open_data(path, layout);
  const detail::ByteRuns all = detail::ByteRuns::all(bytes);
  const std::uint64_t offset = detail::locate_data(in, layout, all);
  Image<float> image(static_cast<int>(w), static_cast<int>(h));
  detail::read_data(in, layout, offset, all, image.pixels.data(), sizeof(float));
  return image;
}

void flip_rows(Image<float>& image) {
  for (int y = 0; y < image.height / 2; ++y)
    std::swap_ranges(&image.at(0, y), &image.at(0, y) + image.width,
                     &image.at(0, image.height - 1 - y));
}

void write_pfm(const std::string& path, const Image<float>& depth) {
  detail::File out = detail::File::create(path);
  // Scale -1: little-endian floats. Rows go bottom to top, as the PFM spec orders them.
  const bool swap = detail::host_is_big_endian();
  char header[64];
  const int n = std::snprintf(header, sizeof header, "Pf\n%d %d\n-1\n", depth.width, depth.height);
  out.write(header, std::size_t(n));
  std::vector<float> row(std::size_t(depth.width));
  for (int y = depth.height - 1; y >= 0; --y) {
    row.assign(&depth.at(0, y), &depth.at(0, y) + depth.width);
    if (swap) detail::swap_bytes(row.data(), row.size(), sizeof(float));
    out.write(row.data(), row.size() * sizeof(float));
  }
  out.close();
}

Image<float> read_pfm(const std::string& path) {
  const std::string text = detail::read_prefix(path, 256);
  // Four whitespace-separated tokens; the single whitespace character after the scale ends it.
  std::string_view tokens[4];
  std::size_t pos = 0;
  for (auto& token : tokens) {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    const std::size_t start = pos;
    while (pos < text.size() && !std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    token = std::string_view(text).substr(start, pos - start);
  }
  if (tokens[0] == "PF") throw_file_error(path, "colour PFM (\"PF\") is not a depth image");
  std::int64_t w = 0, h = 0;
  double scale = 0;
  if (tokens[0] != "Pf" || !detail::parse_int(tokens[1], w) || !detail::parse_int(tokens[2], h) ||
      !detail::parse_double(tokens[3], scale) || scale == 0 || pos >= text.size())
    throw_file_error(path, "not a greyscale PFM file (expected \"Pf\", width, height, scale)");
  detail::DataLayout layout;
  layout.file = path;
  layout.offset = pos + 1;
  layout.big_endian = scale > 0;
  Image<float> image = read_floats(path, w, h, layout);
  flip_rows(image);
  return image;
}

Image<float> read_depth_nrrd(const std::string& path) {
  const detail::NrrdHeader h = detail::read_nrrd_header(path);
  if (h.dimension != 2 || h.type != ScalarType::Float32)
    throw_file_error(
        path, "a depth image must be a 2-D float NRRD (dimension: " + std::to_string(h.dimension) +
                  ", type: " + scalar_name(h.type) + ")");
  return read_floats(path, h.sizes[0], h.sizes[1], h.layout);
}

}  // namespace

void write_depth(const std::string& path, const Image<float>& depth) {
  const DepthFormat format = depth_format(path);
  if (depth.width <= 0 || depth.height <= 0 ||
      depth.pixels.size() != std::size_t(depth.width) * std::size_t(depth.height))
    throw_file_error(path, "cannot write an empty or inconsistent image");
  if (format == DepthFormat::Pfm) return write_pfm(path, depth);
  const std::string fields = "type: float\ndimension: 2\nsizes: " + std::to_string(depth.width) +
                             " " + std::to_string(depth.height) + "\nkinds: domain domain\n";
  detail::write_nrrd_file(path, fields, depth.pixels.data(), depth.pixels.size() * sizeof(float),
                          false);
}

Image<float> read_depth(const std::string& path) {
  const DepthFormat format = depth_format(path);
  detail::require_file(path);
  return format == DepthFormat::Pfm ? read_pfm(path) : read_depth_nrrd(path);
}

}  // namespace isocast
