// Colour images by the file's extension: PNG (png_writer.cpp) or JPEG, through libjpeg-turbo's
// libjpeg API.
#include <algorithm>
#include <csetjmp>
#include <cstdio>  // before jpeglib.h, which uses FILE and size_t without including them
#include <memory>
#include <vector>

#include <jpeglib.h>

#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {
namespace {

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) {
    return char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  });
  return ext;
}

// libjpeg reports errors through a callback that must not return: it jumps back here.
struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
};

void on_jpeg_error(j_common_ptr info) {
  auto* e = reinterpret_cast<JpegError*>(info->err);
  info->err->format_message(info, e->message);
  std::longjmp(e->jump, 1);
}

}  // namespace

ImageFormat image_format(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::Jpeg;
  throw InputError(path + ": " +
                   (ext.empty() ? "no extension to tell the image format by"
                                : "unknown image format '" + ext + "'") +
                   "; the formats are PNG (.png) and JPEG (.jpg, .jpeg)");
}

void write_image(const std::string& path, const Image<Rgba8>& image) {
  if (image_format(path) == ImageFormat::Jpeg)
    write_jpeg(path, image);
  else
    write_png(path, image);
}

void write_jpeg(const std::string& path, const Image<Rgba8>& image, int quality) {
  if (image.width <= 0 || image.height <= 0 || image.width > JPEG_MAX_DIMENSION ||
      image.height > JPEG_MAX_DIMENSION ||
      image.pixels.size() != std::size_t(image.width) * std::size_t(image.height))
    throw_file_error(path, "cannot write an empty or inconsistent image as JPEG");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"),
                                                       &std::fclose);
  if (!file) throw_file_error(path, "cannot open the file for writing");
  // JPEG has no alpha: the colour channels are written as they are.
  std::vector<JSAMPLE> row(std::size_t(image.width) * 3);
  jpeg_compress_struct c{};
  JpegError error;
  c.err = jpeg_std_error(&error.mgr);
  error.mgr.error_exit = on_jpeg_error;
  // Nothing with a destructor is made between setjmp and the last libjpeg call.
  if (setjmp(error.jump)) {
    jpeg_destroy_compress(&c);
    throw_file_error(path, std::string("cannot write JPEG: ") + error.message);
  }
  jpeg_create_compress(&c);
  jpeg_stdio_dest(&c, file.get());
  c.image_width = JDIMENSION(image.width);
  c.image_height = JDIMENSION(image.height);
  c.input_components = 3;
  c.in_color_space = JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, std::clamp(quality, 1, 100), TRUE);
  // 4:4:4, no chroma subsampling: the pixel classes' and the difference image's one-pixel edges
  // of saturated colour keep their colour.
  c.comp_info[0].h_samp_factor = c.comp_info[0].v_samp_factor = 1;
  jpeg_start_compress(&c, TRUE);
  for (int y = 0; y < image.height; ++y) {
    const Rgba8* p = &image.pixels[std::size_t(y) * std::size_t(image.width)];
    for (int x = 0; x < image.width; ++x) {
      row[std::size_t(x) * 3] = p[x].r;
      row[std::size_t(x) * 3 + 1] = p[x].g;
      row[std::size_t(x) * 3 + 2] = p[x].b;
    }
    JSAMPROW rows[1] = {row.data()};
    jpeg_write_scanlines(&c, rows, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  if (std::fflush(file.get()) != 0 || std::ferror(file.get()))
    throw_file_error(path, "cannot write JPEG: the write failed");
}

}  // namespace isocast
