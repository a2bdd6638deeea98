#include "gl/volume_texture.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "isocast/error.h"
#include "shaders/contract.h"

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

std::unique_ptr<VolumeTexture> VolumeTexture::upload(const Volume& volume, int max_brick_size) {
  const Dims& d = volume.dims();
  const Format f = format_for(volume.type());
  const std::string what = (volume.source.empty() ? std::string("volume") : volume.source) + ": " +
                           size_text(d) + " " + scalar_name(volume.type());
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max_size);
  const bool forced = max_brick_size > 0 && max_brick_size < max_size;
  const std::int64_t side = forced ? max_brick_size : max_size;

  // Bricks per axis, as few as fit `side`, of equal size (stride + 1) but the last: brick b
  // covers voxels b * stride .. b * stride + stride, so the bricks overlap by one voxel.
  std::array<std::int64_t, 3> grid{}, stride{};
  Dims cell{};  // the largest brick, the atlas' slot
  std::int64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    grid[a] = d[a] <= side ? 1 : (d[a] - 2) / (side - 1) + 1;    // ceil((d - 1) / (side - 1))
    stride[a] = grid[a] == 1 ? d[a] : (d[a] - 2) / grid[a] + 1;  // ceil((d - 1) / grid)
    cell[a] = grid[a] == 1 ? d[a] : stride[a] + 1;
    count *= grid[a];
  }
  // The atlas: slots filled x first, then y, then z, each axis within GL_MAX_3D_TEXTURE_SIZE.
  Dims slots{1, 1, 1}, atlas = d;
  if (count > 1) {
    const Dims fit{max_size / cell[0], max_size / cell[1], max_size / cell[2]};
    slots[0] = std::min(count, fit[0]);
    slots[1] = std::min((count - 1) / slots[0] + 1, fit[1]);
    slots[2] = (count - 1) / (slots[0] * slots[1]) + 1;
    GLint64 table_bytes = 0;  // the offsets' storage buffer
    glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &table_bytes);
    if (slots[2] > fit[2] || count > std::numeric_limits<int>::max() ||
        count * std::int64_t(sizeof(shader::ivec4)) > table_bytes)
      throw InputError(what + " needs " + std::to_string(count) + " bricks of " + size_text(cell) +
                       ", more than one 3-D texture holds on " + renderer_text() +
                       " (GL_MAX_3D_TEXTURE_SIZE is " + std::to_string(max_size) +
                       (forced ? ", bricks forced smaller" : "") + ") (use --backend cpu)");
    for (int a = 0; a < 3; ++a) atlas[a] = slots[a] * cell[a];
  }
  const std::size_t bytes =
      std::size_t(atlas[0]) * std::size_t(atlas[1]) * std::size_t(atlas[2]) * f.texel_bytes;

  // Free memory where the driver tells it (NVIDIA, AMD); elsewhere the proxy and the
  // allocation's GL_OUT_OF_MEMORY below decide. Bricking does not help here: all are resident.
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

  glTexImage3D(GL_PROXY_TEXTURE_3D, 0, GLint(f.storage), GLsizei(atlas[0]), GLsizei(atlas[1]),
               GLsizei(atlas[2]), 0, GL_RED, GL_UNSIGNED_BYTE, nullptr);
  GLint proxy_width = 0;
  glGetTexLevelParameteriv(GL_PROXY_TEXTURE_3D, 0, GL_TEXTURE_WIDTH, &proxy_width);
  if (proxy_width == 0)
    throw InputError(what + " (" + mib(double(bytes)) + (count > 1 ? " in bricks" : "") +
                     ") is more than " + renderer_text() +
                     " accepts for one 3-D texture (use --backend cpu)");

  while (glGetError() != GL_NO_ERROR) {
  }
  std::unique_ptr<VolumeTexture> t(new VolumeTexture);
  t->grid_ = {int(grid[0]), int(grid[1]), int(grid[2])};
  t->stride_ = {int(stride[0]), int(stride[1]), int(stride[2])};
  t->fetch_ = f.fetch;
  t->scale_ = f.scale;
  t->bytes_ = bytes;
  const auto out_of_memory = [&] {
    return InputError(what + " needs " + mib(double(bytes)) + " of texture memory: " +
                      renderer_text() + " is out of memory (use --backend cpu)");
  };
  glCreateTextures(GL_TEXTURE_3D, 1, &t->texture_);
  glTextureStorage3D(t->texture_, 1, f.storage, GLsizei(atlas[0]), GLsizei(atlas[1]),
                     GLsizei(atlas[2]));
  if (glGetError() == GL_OUT_OF_MEMORY) throw out_of_memory();
  glTextureParameteri(t->texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t->texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(t->texture_, w, GL_CLAMP_TO_EDGE);
  // The filter gives a neighbouring slot's voxels weight 0: they must be numbers, not NaN.
  if (count > 1) glClearTexImage(t->texture_, 0, GL_RED, GL_FLOAT, nullptr);
  if (f.view) {
    // The integer view shares the storage: uploads through it keep every bit (a GL_SHORT
    // upload into R16_SNORM would clamp -32768 to -32767), and texelFetch reads integers.
    glGenTextures(1, &t->view_);
    glTextureView(t->view_, GL_TEXTURE_3D, t->texture_, f.view, 0, 1, 0, 1);
    glTextureParameteri(t->view_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t->view_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  const GLuint target = t->view_ ? t->view_ : t->texture_;

  // Each brick's box is read straight from the volume (row length and image height are the
  // volume's) in slabs of z, converted where the type has no texture format of its own.
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, f.convert ? 0 : GLint(d[0]));
  glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, f.convert ? 0 : GLint(d[1]));
  std::vector<float> converted;
  std::vector<shader::ivec4> offsets;
  const std::size_t voxel_bytes = scalar_size(volume.type());
  for (std::int64_t id = 0; id < count; ++id) {
    const Dims b{id % grid[0], id / grid[0] % grid[1], id / (grid[0] * grid[1])};
    const Dims slot{id % slots[0], id / slots[0] % slots[1], id / (slots[0] * slots[1])};
    Dims o{}, at{}, n{};  // first voxel in the volume and in the atlas, size
    for (int a = 0; a < 3; ++a) {
      o[a] = b[a] * stride[a];
      at[a] = slot[a] * cell[a];
      n[a] = std::min(cell[a], d[a] - o[a]);
    }
    offsets.push_back(
        {std::int32_t(at[0] - o[0]), std::int32_t(at[1] - o[1]), std::int32_t(at[2] - o[2]), 0});
    const std::size_t slice = std::size_t(n[0]) * std::size_t(n[1]);
    const std::int64_t slab =
        std::max<std::int64_t>(1, std::int64_t((std::size_t(64) << 20) / (slice * 4)));
    for (std::int64_t z = 0; z < n[2]; z += slab) {
      const std::int64_t nz = std::min(slab, n[2] - z);
      const auto index = [&](std::int64_t y, std::int64_t zz) {
        return (std::size_t(o[2] + z + zz) * std::size_t(d[1]) + std::size_t(o[1] + y)) *
                   std::size_t(d[0]) +
               std::size_t(o[0]);
      };
      const void* src = static_cast<const char*>(volume.data()) + index(0, 0) * voxel_bytes;
      if (f.convert) {
        converted.resize(slice * std::size_t(nz));
        visit_scalar(volume, [&](const auto* data) {
          float* out = converted.data();
          for (std::int64_t zz = 0; zz < nz; ++zz)
            for (std::int64_t y = 0; y < n[1]; ++y)
              for (std::int64_t x = 0; x < n[0]; ++x) *out++ = float(data[index(y, zz) + x]);
        });
        src = converted.data();
      }
      glTextureSubImage3D(target, 0, GLint(at[0]), GLint(at[1]), GLint(at[2] + z), GLsizei(n[0]),
                          GLsizei(n[1]), GLsizei(nz), f.upload_fmt, f.upload_type, src);
    }
  }
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, 0);
  if (glGetError() == GL_OUT_OF_MEMORY) throw out_of_memory();
  if (count > 1) {
    glCreateBuffers(1, &t->offsets_);
    glNamedBufferStorage(t->offsets_, GLsizeiptr(offsets.size() * sizeof(shader::ivec4)),
                         offsets.data(), 0);
  }
  return t;
}

VolumeTexture::~VolumeTexture() {
  if (offsets_) glDeleteBuffers(1, &offsets_);
  if (view_) glDeleteTextures(1, &view_);
  if (texture_) glDeleteTextures(1, &texture_);
}

}  // namespace isocast::gl
