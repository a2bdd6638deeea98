#include "gl/volume_texture.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "isocast/error.h"

namespace isocast::gl {
namespace {

struct Format {
  GLenum storage;     // normalized or float internal format
  GLenum view;        // integer view for exact texelFetch, or 0
  GLenum upload_fmt;  // pixel transfer format and type
  GLenum upload_type;
  VolumeTexture::Fetch fetch;
  double scale;
  std::size_t texel_bytes;
  bool convert;  // the host converts the voxels to float first
};

Format format_for(ScalarType t) {
  using F = VolumeTexture::Fetch;
  switch (t) {
    case ScalarType::UInt8:
      return {GL_R8, GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, F::UInt, 255, 1, false};
    case ScalarType::Int8:
      return {GL_R8_SNORM, GL_R8I, GL_RED_INTEGER, GL_BYTE, F::Int, 127, 1, false};
    case ScalarType::UInt16:
      return {GL_R16, GL_R16UI, GL_RED_INTEGER, GL_UNSIGNED_SHORT, F::UInt, 65535, 2, false};
    case ScalarType::Int16:
      return {GL_R16_SNORM, GL_R16I, GL_RED_INTEGER, GL_SHORT, F::Int, 32767, 2, false};
    case ScalarType::Float32:
      return {GL_R32F, 0, GL_RED, GL_FLOAT, F::Float, 1, 4, false};
    case ScalarType::UInt32:
    case ScalarType::Int32:
    case ScalarType::Float64:
      break;
  }
  return {GL_R32F, 0, GL_RED, GL_FLOAT, F::Float, 1, 4, true};
}

std::string size_text(const Dims& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

std::string renderer_text() {
  return reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

std::string mib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", bytes / (1024.0 * 1024.0));
  return buf;
}

}  // namespace

std::uint64_t VolumeTexture::fingerprint(const Volume& volume) {
  const auto* bytes = static_cast<const unsigned char*>(volume.data());
  const std::size_t size = scalar_size(volume.type()), count = volume.voxel_count();
  const std::size_t stride = std::max<std::size_t>(1, count / 4096);
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the sampled voxels' bytes
  for (std::size_t v = 0; v < count; v += stride)
    for (std::size_t b = 0; b < size; ++b) h = (h ^ bytes[v * size + b]) * 1099511628211ull;
  return h;
}

std::unique_ptr<VolumeTexture> VolumeTexture::upload(const Volume& volume) {
  const Dims& d = volume.dims();
  const Format f = format_for(volume.type());
  const std::string what = (volume.source.empty() ? std::string("volume") : volume.source) + ": " +
                           size_text(d) + " " + scalar_name(volume.type());
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max_size);
  for (int a = 0; a < 3; ++a)
    if (d[a] > max_size)
      throw InputError(what + " does not fit one 3-D texture: GL_MAX_3D_TEXTURE_SIZE is " +
                       std::to_string(max_size) + " on " + renderer_text() +
                       " (bricking is not supported yet; use --backend cpu)");
  const std::size_t bytes = volume.voxel_count() * f.texel_bytes;

  // Free memory where the driver tells it (NVIDIA, AMD); elsewhere the proxy and the
  // allocation's GL_OUT_OF_MEMORY below decide.
  GLint free_kib = -1;
  if (epoxy_has_gl_extension("GL_NVX_gpu_memory_info")) {
    glGetIntegerv(GL_GPU_MEMORY_INFO_CURRENT_AVAILABLE_VIDMEM_NVX, &free_kib);
  } else if (epoxy_has_gl_extension("GL_ATI_meminfo")) {
    GLint info[4] = {-1, 0, 0, 0};
    glGetIntegerv(GL_TEXTURE_FREE_MEMORY_ATI, info);
    free_kib = info[0];
  }
  if (free_kib >= 0 && double(bytes) > double(free_kib) * 1024.0)
    throw InputError(what + " needs " + mib(double(bytes)) + " of texture memory, " +
                     renderer_text() + " has " + mib(double(free_kib) * 1024.0) +
                     " free (use --backend cpu)");

  glTexImage3D(GL_PROXY_TEXTURE_3D, 0, GLint(f.storage), GLsizei(d[0]), GLsizei(d[1]),
               GLsizei(d[2]), 0, GL_RED, GL_UNSIGNED_BYTE, nullptr);
  GLint proxy_width = 0;
  glGetTexLevelParameteriv(GL_PROXY_TEXTURE_3D, 0, GL_TEXTURE_WIDTH, &proxy_width);
  if (proxy_width == 0)
    throw InputError(what + " (" + mib(double(bytes)) + ") is more than " + renderer_text() +
                     " accepts for one 3-D texture (use --backend cpu)");

  while (glGetError() != GL_NO_ERROR) {
  }
  std::unique_ptr<VolumeTexture> t(new VolumeTexture);
  t->fetch_ = f.fetch;
  t->scale_ = f.scale;
  t->bytes_ = bytes;
  t->data_ = volume.data();
  t->dims_ = d;
  t->type_ = volume.type();
  t->fingerprint_ = fingerprint(volume);
  glCreateTextures(GL_TEXTURE_3D, 1, &t->texture_);
  glTextureStorage3D(t->texture_, 1, f.storage, GLsizei(d[0]), GLsizei(d[1]), GLsizei(d[2]));
  if (glGetError() == GL_OUT_OF_MEMORY)
    throw InputError(what + " needs " + mib(double(bytes)) + " of texture memory: " +
                     renderer_text() + " is out of memory (use --backend cpu)");
  glTextureParameteri(t->texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t->texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(t->texture_, w, GL_CLAMP_TO_EDGE);
  if (f.view) {
    // The integer view shares the storage: uploads through it keep every bit (a GL_SHORT
    // upload into R16_SNORM would clamp -32768 to -32767), and texelFetch reads integers.
    glGenTextures(1, &t->view_);
    glTextureView(t->view_, GL_TEXTURE_3D, t->texture_, f.view, 0, 1, 0, 1);
    glTextureParameteri(t->view_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t->view_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  const GLuint target = t->view_ ? t->view_ : t->texture_;

  // Upload in slabs of z, converting where the type has no texture format of its own.
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const std::size_t slice = std::size_t(d[0]) * std::size_t(d[1]);
  const std::size_t slab = std::max<std::size_t>(1, (std::size_t(64) << 20) / (slice * 4));
  std::vector<float> converted;
  for (std::int64_t z = 0; z < d[2]; z += std::int64_t(slab)) {
    const std::int64_t nz = std::min<std::int64_t>(std::int64_t(slab), d[2] - z);
    const std::size_t first = std::size_t(z) * slice, count = std::size_t(nz) * slice;
    const void* src = static_cast<const char*>(volume.data()) + first * scalar_size(volume.type());
    if (f.convert) {
      converted.resize(count);
      visit_scalar(volume, [&](const auto* data) {
        for (std::size_t i = 0; i < count; ++i) converted[i] = float(data[first + i]);
      });
      src = converted.data();
    }
    glTextureSubImage3D(target, 0, 0, 0, GLint(z), GLsizei(d[0]), GLsizei(d[1]), GLsizei(nz),
                        f.upload_fmt, f.upload_type, src);
  }
  if (glGetError() == GL_OUT_OF_MEMORY)
    throw InputError(what + " needs " + mib(double(bytes)) + " of texture memory: " +
                     renderer_text() + " is out of memory (use --backend cpu)");
  return t;
}

VolumeTexture::~VolumeTexture() {
  if (view_) glDeleteTextures(1, &view_);
  if (texture_) glDeleteTextures(1, &texture_);
}

}  // namespace isocast::gl
