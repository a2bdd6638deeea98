// Sort-last compositing of distributed parts (isocast/distributed.h): the parts' premultiplied
// colours summed front to back as one ray sums its crossings, finished over the background by
// the kernels' own code (shaders/kernel_pixel.glsl).
#include "core/frame_params.h"
#include "isocast/distributed.h"

namespace isocast::shader {

// The finished pixel of the kernels, compiled as C++ (as src/cpu/ray_kernel.h compiles them).
class PixelFinish {
 public:
  explicit PixelFinish(const FrameParams& params) : P(params) {}

 private:
  const FrameParams& P;

 public:
#include "shaders/kernel_pixel.glsl"
};

}  // namespace isocast::shader

namespace isocast {

std::vector<PartPixel> part_pixels(const Frame& frame) {
  std::vector<PartPixel> out(frame.depth.pixels.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {frame.premultiplied.pixels[i], frame.depth.pixels[i], frame.layer.pixels[i]};
  return out;
}

void composite_parts(const std::vector<const PartPixel*>& parts, std::size_t count,
                     const Rgba& background, Rgba8* color, float* depth, std::int8_t* layer) {
  shader::FrameParams params{};
  params.background = {background.r, background.g, background.b, background.a};
  shader::PixelFinish finish(params);
  for (std::size_t i = 0; i < count; ++i) {
    // The kernel's arithmetic (kernel_ray.glsl composite): acc += (1 - acc.a) * part. A lone
    // part, or one behind empty ones, is then copied exactly: 0 + 1 * x is x.
    shader::vec4 acc(0.0f);
    float d = kMissDepth;
    int l = kMissLayer;
    for (const PartPixel* part : parts) {
      if (acc.a >= ISOCAST_OPAQUE_ALPHA) break;
      const PartPixel& p = part[i];
      const float w = 1.0f - acc.a;
      const shader::vec4 c(p.premultiplied.r, p.premultiplied.g, p.premultiplied.b,
                           p.premultiplied.a);
      acc = acc + c * w;
      if (l == kMissLayer && p.layer != kMissLayer) {
        d = p.depth;
        l = p.layer;
      }
    }
    const shader::uvec4 c = finish.premultiplied_to_rgba8(acc);
    color[i] = {std::uint8_t(c.r), std::uint8_t(c.g), std::uint8_t(c.b), std::uint8_t(c.a)};
    depth[i] = d;
    layer[i] = std::int8_t(l);
  }
}

}  // namespace isocast
