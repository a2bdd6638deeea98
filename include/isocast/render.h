// One renderer interface, two backends: the CPU reference and the OpenGL 4.5 compute backend
// (isocast/gl.h). make_renderer() picks one by name; both draw the same frames (docs/design.md).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isocast/camera.h"
#include "isocast/image.h"
#include "isocast/stats.h"
#include "isocast/volume.h"

namespace isocast {

// The limits of the kernels (shaders/contract.h defines them; a static_assert keeps these equal).
inline constexpr int kMaxSurfaces = 8;
inline constexpr int kMinN = 1, kMaxN = 64;
inline constexpr int kMaxImageSide = 16384;
inline constexpr int kMaxRefineIterations = 30;

struct Rgba {
  float r = 1, g = 1, b = 1, a = 1;
};

// One isosurface: a value in data units and a colour whose alpha is its opacity. An opaque
// surface (a = 1) ends the ray; a transparent one is composited front to back.
struct Surface {
  double value = 0;
  Rgba color;
};

// Blinn-Phong with a headlight (the light sits at the eye), two-sided.
struct Shading {
  float ambient = 0.15f, diffuse = 0.75f, specular = 0.3f, shininess = 40.0f;
};

// A ray's part in distributed rendering (isocast/distributed.h): the lattice samples whose
// positions lie in the half-open box lo <= p < hi of the whole volume's index space (an
// infinite bound at the volume's faces), and the segment to the first of them from the sample
// before it. The parts of a split partition space, so each crossing is found in one part.
struct RayPart {
  Vec3 lo, hi;
};

// What is drawn and how: the algorithm, the same on every backend. The defaults are the fastest
// exact method: certified two-pass with skipping, the plain ray caster's image bit for bit.
struct RenderSettings {
  std::vector<Surface> surfaces;
  // Exact: the true isosurface of the trilinear field, found per voxel cell; every method
  // draws it bit for bit (certified two-pass, skipping on or off). Sampled: the lattice of
  // `step` and `refine_iterations`, for reproducing the paper and renderers that sample.
  Intersect intersect = Intersect::Exact;
  Method method = Method::TwoPass;
  int n = 4;  // two-pass reduction factor of the auxiliary image T
  // Texels per side that two-pass reads before culling a pixel: 2 is the paper's 2x2; 4 adds
  // the ring around it, so a surface poking between two missing texels is still traced.
  int cull_footprint = 4;
  // Two-pass: after pass 2, a missed pixel next to a hit marches the part of its ray pass 2
  // skipped, round after round (src/cpu/growth.h), so every silhouette T saw ends where the
  // baseline's does; the pixels it marches get the baseline's result bit for bit.
  bool growth = true;
  // Two-pass, certified (docs/design.md): every pixel starts where the min-max pyramid proves
  // that no ray of its cell of T can have met a surface yet, and marches to its end; the image
  // is the baseline's bit for bit at every n. Off: the paper's method, whose starts come from T
  // alone (lossy where a surface lies between T's rays; growth then applies).
  bool certify = true;
  SkipMode skip = SkipMode::MinMax;
  // The pyramid's cell sides in voxel cells, finest first: powers of two, each larger than the
  // one before, at most 4 levels (docs/design.md gives the measured choice).
  std::vector<int> skip_cells = {4, 32};
  // Inside an active cell of the pyramid the walks look down to voxel cells, whose 8 voxels
  // show whether a crossing can be there at all.
  bool skip_voxels = true;
  // Sampled intersection only: world mm between samples (0: half the smallest voxel spacing),
  // and bisection steps inside the crossing step. (Exact keeps the step's lattice only to
  // place T's crossings.)
  double step = 0;
  int refine_iterations = 6;
  Rgba background{0, 0, 0, 1};
  Shading shading;
  // Two-pass: count T's lone and tooth texels for the adaptive n (FrameStats::analysis). The GL
  // backend does it on the CPU while the GPU runs pass 2.
  bool analyze_aux = false;
  // Distributed rendering (isocast/distributed.h): draw only this part of every ray, from a
  // volume that holds its voxels (a brick with its ghost voxels: part_voxels()); the frame
  // then keeps each pixel's premultiplied colour for compositing (Frame::premultiplied).
  // Unset: the whole ray. The CPU backend only.
  std::optional<RayPart> part;
};

// Every entry point (isocast render, view and sequence, the viewer, saved views, Python's
// render()) starts from RenderSettings{} with the n chosen by the adaptive controller
// (adaptive.h) frame by frame: with certification no n loses a pixel, so n decides speed only.
inline constexpr bool kDefaultAdaptiveN = true;

// Throws InputError for what no backend can render: no volume, an image side outside
// 1..kMaxImageSide, no surface or more than kMaxSurfaces, refinement outside 0..30, n outside
// kMinN..kMaxN or a footprint other than 2 or 4 (two-pass), a bad step (resolve_step), or rays
// longer than T's packed lattice index can hold.
void validate_settings(const Volume& volume, const Camera& camera, const RenderSettings& settings);

// The sample step the settings resolve to for this volume (InputError when it is not positive
// and finite, or under 1/64 of the smallest voxel spacing).
double resolve_step(const Volume& volume, const RenderSettings& settings);

// Whether the settings' frame needs the volume's min-max pyramid: to skip, or to certify.
bool needs_pyramid(const RenderSettings& settings);
// Whether a two-pass frame of these settings runs growth: only uncertified (certified frames
// lose nothing to find again).
bool runs_growth(const RenderSettings& settings);

inline constexpr float kMissDepth = std::numeric_limits<float>::infinity();  // no hit
inline constexpr std::int8_t kMissLayer = -1;

struct Frame {
  Image<Rgba8> color;
  Image<float> depth;               // world distance from the ray origin to the first hit
  Image<std::int8_t> layer;         // index in RenderSettings::surfaces of the first hit, or -1
  Image<std::uint8_t> pixel_class;  // PixelClass per pixel
  // With RenderSettings::part: each pixel's colour before the background, premultiplied by
  // its alpha (what compositing the parts sums front to back).
  Image<Rgba> premultiplied;
  // Two-pass only: the auxiliary image T at 1/n resolution (first-hit depth and layer).
  Image<float> aux_depth;
  Image<std::int8_t> aux_layer;
  FrameStats stats;
};

// Backend knobs, which change how fast a frame is made, never what it shows.
struct CpuOptions {
  int threads = 0;  // 0: all hardware threads
};
struct GlOptions {
  // Trilinear samples by the texture unit (GL_LINEAR) instead of 8 texelFetch and the CPU's
  // lerps, isovalues divided by the format's scale. Faster; GPUs (NVIDIA, AMD) interpolate with
  // 8-bit weights, so it is not the CPU's arithmetic (llvmpipe's filter is float).
  bool hardware_filtering = false;
  // The largest brick side in voxels: 0 takes GL_MAX_3D_TEXTURE_SIZE; 2 or more forces volumes
  // wider than that into bricks (tests, `isocast render --gl-brick-size`). Bricked texelFetch
  // renders equal unbricked ones bit for bit (docs/design.md); FrameStats::bricks counts them.
  int max_brick_size = 0;
  // Count samples per pass and class (FrameStats). The kernels then run their stats variant,
  // with counters the fast path does not pay for; false leaves those figures 0. The CPU
  // backend always counts.
  bool count_samples = true;
};
struct RendererOptions {
  CpuOptions cpu;
  GlOptions gl;
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  virtual Backend backend() const = 0;
  // Throws InputError for settings that cannot be rendered (validate_settings).
  virtual Frame render(const Volume& volume, const Camera& camera,
                       const RenderSettings& settings) = 0;
  // Takes this backend's part of the options for the next frames.
  virtual void set_options(const RendererOptions& options) = 0;
  // The volume a coming frame will draw (the next step of a series). GL uploads it into a
  // second texture during the next render(), after that frame's passes are dispatched, so the
  // copy overlaps the GPU's drawing and the frame that draws it finds it there
  // (FrameStats::prefetch_ms); it is skipped when the two would not fit together. The CPU
  // reads the volume where it is: nothing to do. (Pure, so that a wrapper cannot drop it.)
  virtual void prefetch(const Volume& next) = 0;
};

std::unique_ptr<Renderer> make_cpu_renderer(const CpuOptions& options = {});

// "cpu": the reference backend. "gl": OpenGL 4.5 through EGL (isocast/gl.h); without a usable
// context an InputError says what was tried and suggests the cpu backend. "auto": gl when a
// context can be made on a GPU (and the build has GL), else cpu: a software rasteriser
// (llvmpipe, SwiftShader, ...) is slower than the CPU reference, so auto leaves it to "gl".
// The reason for the choice goes to `why`, when given, and to every frame's
// FrameStats::backend_reason. InputError for another name.
std::unique_ptr<Renderer> make_renderer(const std::string& backend = "auto",
                                        const RendererOptions& options = {},
                                        std::string* why = nullptr);

}  // namespace isocast
