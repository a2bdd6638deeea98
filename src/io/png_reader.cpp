// PNG reader through libpng's simplified API: any PNG to 8-bit RGBA (for comparing a peer
// renderer's image with ours in `isocast bench`).
#include <png.h>

#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

Image<Rgba8> read_png(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw_file_error(path, std::string("cannot read PNG: ") + png.message);
  png.format = PNG_FORMAT_RGBA;
  Image<Rgba8> image(int(png.width), int(png.height));
  if (!png_image_finish_read(&png, nullptr, image.pixels.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw_file_error(path, "cannot decode PNG: " + why);
  }
  return image;
}

}  // namespace isocast
