// One renderer interface, several backends (cpu, later gl). The CPU backend is the reference.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isocast/camera.h"
#include "isocast/image.h"
#include "isocast/volume.h"

namespace isocast {

struct Rgba {
  float r = 1, g = 1, b = 1, a = 1;
};

// One isosurface: a value in data units and a colour whose alpha is its opacity. An opaque
// surface (a = 1) ends the ray; a transparent one is composited front to back.
struct Surface {
  double value = 0;
  Rgba color;
};

enum class Method { Baseline, TwoPass };
const char* method_name(Method m);
std::optional<Method> parse_method(const std::string& name);  // "baseline" or "twopass"

// Blinn-Phong with a headlight (the light sits at the eye), two-sided.
struct Shading {
  float ambient = 0.15f, diffuse = 0.75f, specular = 0.3f, shininess = 40.0f;
};

struct RenderSettings {
  std::vector<Surface> surfaces;
  Method method = Method::Baseline;
  int n = 4;  // two-pass reduction factor of the auxiliary image T
  // Texels per side that two-pass reads before culling a pixel: 2 is the paper's 2x2; 4 adds
  // the ring around it, so a surface poking between two missing texels is still traced.
  int cull_footprint = 4;
  // Two-pass: after pass 2, a missed pixel next to a hit marches the part of its ray pass 2
  // skipped, round after round (src/cpu/growth.h), so every silhouette T saw ends where the
  // baseline's does; pixels it marches get the baseline's result bit for bit. It finds the thin
  // rims and ridges between T's rays, the bulk of the hit/miss mismatches, for 3-8% samples.
  bool growth = true;
  double step = 0;            // world mm between samples; 0: half the smallest voxel spacing
  int refine_iterations = 6;  // bisection steps inside the crossing step
  Rgba background{0, 0, 0, 1};
  Shading shading;
  int threads = 0;  // CPU backend: 0 = all hardware threads
  // Count samples per pass and class (FrameStats::samples*, class_samples). The GL backend then
  // runs its stats variant, with counters the fast path does not pay for; false leaves those
  // figures 0 there. The CPU backend always counts.
  bool collect_stats = true;
  // Two-pass: count T's lone and tooth texels for the adaptive n (FrameStats::aux). The GL
  // backend does it on the CPU while the GPU runs pass 2.
  bool analyze_aux = false;
};

// Per-pixel classes of the two-pass algorithm (the paper's Fig. 4); the baseline traces all.
enum class PixelClass : std::uint8_t { Traced, Culled, Inner, Outline, LayerChange, Count };
const char* pixel_class_name(PixelClass c);
inline constexpr int kPixelClassCount = int(PixelClass::Count);

// T's texels that hold the isosurface (any layer hit). Lone: none of its 4-neighbours does;
// tooth: exactly one does (neighbours outside T count as empty). algorithm.md §3.
struct AuxAnalysis {
  std::uint64_t texels = 0, hits = 0, lone = 0, tooth = 0;
  double s = 0;  // (lone + tooth) / texels
};

struct FrameStats {
  std::string backend, method, renderer;  // renderer: e.g. the GL renderer string
  int width = 0, height = 0, n = 1, threads = 1;
  int bricks = 0;  // GL: the bricks the volume is split into (1 when unbricked); 0 on the CPU
  double step = 0;
  // Volume samples (trilinear fetches) spent finding crossings: marching and refinement.
  std::uint64_t samples = 0, samples_pass1 = 0, samples_pass2 = 0;
  std::uint64_t samples_shading = 0;  // gradient fetches, the same for every method
  std::array<std::uint64_t, kPixelClassCount> class_pixels{}, class_samples{};
  std::uint64_t hit_pixels = 0;
  // Two-pass: pixels that hit although none of their cell's four texels did (traced only
  // because the ring around the cell saw a surface). Each shows a surface finer than T's grid.
  std::uint64_t rescued_pixels = 0;
  // Two-pass growth: pixels it searched again, those that then hit, and its rounds.
  std::uint64_t grown_pixels = 0, grown_hits = 0;
  int growth_rounds = 0;
  double time_ms = 0, time_pass1_ms = 0, time_pass2_ms = 0, time_growth_ms = 0;
  // Set when RenderSettings::analyze_aux: the analysis, its CPU time, and what it cost the
  // frame (the part of it the frame had to wait for).
  bool aux_analyzed = false;
  AuxAnalysis aux;
  double analysis_ms = 0, analysis_wait_ms = 0;
  int next_n = 0;  // the n an adaptive controller chose for the next frame; 0 when none

  std::string to_json() const;  // the `--stats` object (keys as the field names)
};

inline constexpr float kMissDepth = std::numeric_limits<float>::infinity();  // no hit
inline constexpr std::int8_t kMissLayer = -1;

struct Frame {
  Image<Rgba8> color;
  Image<float> depth;               // world distance from the ray origin to the first hit
  Image<std::int8_t> layer;         // index in RenderSettings::surfaces of the first hit, or -1
  Image<std::uint8_t> pixel_class;  // PixelClass per pixel
  // Two-pass only: the auxiliary image T at 1/n resolution (first-hit depth and layer).
  Image<float> aux_depth;
  Image<std::int8_t> aux_layer;
  FrameStats stats;
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  virtual std::string name() const = 0;
  // Throws InputError for settings that cannot be rendered (no surfaces, bad n or step).
  virtual Frame render(const Volume& volume, const Camera& camera,
                       const RenderSettings& settings) = 0;
};

std::unique_ptr<Renderer> make_cpu_renderer();

// Every backend's first check: a volume to render and an image size within 1..16384.
void check_render_inputs(const Volume& volume, const Camera& camera);

// The sample step the settings resolve to for this volume.
double resolve_step(const Volume& volume, const RenderSettings& settings);

}  // namespace isocast
