// PNG writer for colour images, through libpng's simplified API (8-bit sRGB RGBA).
#include <png.h>

#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

void write_png(const std::string& path, const Image<Rgba8>& image) {
  static_assert(sizeof(Rgba8) == 4, "rows are handed to libpng as packed RGBA bytes");
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != std::size_t(image.width) * std::size_t(image.height))
    throw_file_error(path, "cannot write an empty or inconsistent image");
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = png_uint_32(image.width);
  png.height = png_uint_32(image.height);
  png.format = PNG_FORMAT_RGBA;
  // zlib's fastest level and no per-row filter search: a 1024x1024 frame in a fifth of the
  // instructions, its file about 40% larger (docs/benchmarks.md); the same pixels.
  png.flags = PNG_IMAGE_FLAG_FAST;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.pixels.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw_file_error(path, "cannot write PNG: " + why);
  }
}

}  // namespace isocast
