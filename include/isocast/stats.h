// What a frame cost and how exact it is: its samples and times per pass and per pixel class,
// T's analysis for the adaptive n, and, when it was compared, its fidelity against the plain
// baseline (algorithm.md §5). Every backend fills the same FrameStats.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace isocast {

enum class Method { Baseline, TwoPass };
const char* method_name(Method m);
std::optional<Method> parse_method(const std::string& name);  // "baseline" or "twopass"

// Empty-space skipping (algorithm.md §6): with the volume's min-max pyramid every march skips
// what cannot hold an isovalue, and the image stays the same bit for bit.
enum class SkipMode { None, MinMax };
const char* skip_mode_name(SkipMode m);                       // "none", "minmax"
std::optional<SkipMode> parse_skip_mode(const std::string& name);

// How a ray finds the isosurface. Exact: the first root of the trilinear field in every voxel
// cell it passes (algorithm.md §7), the true surface. Sampled: crossings between samples every
// `step` mm, refined by bisection (the paper's and most renderers' way; steps over features
// thinner than a step).
enum class Intersect { Exact, Sampled };
const char* intersect_name(Intersect i);                      // "exact", "sampled"
std::optional<Intersect> parse_intersect(const std::string& name);

// WebGl2: the page's WebGL2 backend (web/src/webgl2/), whose frames the web session decodes.
enum class Backend { Cpu, Gl, WebGl2 };
const char* backend_name(Backend b);  // "cpu", "gl", "webgl2"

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

// A render against the plain baseline of the same camera, size and step (compare_frames).
// The headline is wrong_pixels: every pixel that is not the baseline's, whatever the reason;
// the rest are its parts.
struct Fidelity {
  std::uint64_t pixels = 0;
  // Hit/miss or the first layer differs, or the depth by more than one step, or a colour
  // channel by more than 2/255.
  std::uint64_t wrong_pixels = 0;
  double wrong_share = 0;
  std::uint64_t hit_miss_mismatch = 0;                           // one hit where the other missed
  std::uint64_t layer_mismatch = 0;                              // both hit, different first layer
  double max_depth_error_steps = 0, mean_depth_error_steps = 0;  // both hit the same layer
  std::uint64_t depth_mismatch = 0;  // both hit the same layer, depths more than a step apart
  double max_color_error = 0, mean_color_error = 0;              // RGB, 0..255, per channel
  double psnr_db = 0;               // +inf when the colours are identical
  std::uint64_t pixels_over_2 = 0;  // any channel differs by more than 2/255
  double share_over_2 = 0;

  double hit_miss_share() const { return pixels ? double(hit_miss_mismatch) / pixels : 0; }
  bool identical() const {
    return max_color_error == 0 && hit_miss_mismatch == 0 && layer_mismatch == 0 &&
           max_depth_error_steps == 0;
  }
};

// What a baseline of the same view cost, and how much less this frame did (baseline / frame).
// Work is counted in voxel reads (FrameStats::voxel_reads), one unit for both intersections.
// Times are the frames' without the min-max pyramid's build (FrameStats::skip_build_ms): the
// build is once per volume, and whichever frame comes first pays it.
struct Speedup {
  std::uint64_t baseline_reads = 0;
  double baseline_time_ms = 0;
  double reads = 0, time = 0;
};

// A frame compared with the baselines of the same view: its fidelity against the plain
// baseline (every sample marched), its speed-up over it, and, when rendered, over the skipping
// baseline (RenderSettings::skip, the fair one).
struct Comparison {
  Fidelity fidelity;
  Speedup plain;
  std::optional<Speedup> skipping;
};

// Volume samples (trilinear fetches) spent finding crossings, marching and refining, and the
// time they took. Shading's gradient fetches are counted apart (FrameStats::samples_shading).
struct PassStats {
  std::uint64_t samples = 0;  // sampled intersection
  // Exact intersection: voxel values read (8 per voxel cell tested, 24 more per shaded hit)
  // and voxel cells tested.
  std::uint64_t reads = 0, cell_tests = 0;
  // The walks' cell steps (skip_cells_visited is their sum over the passes and growth): pass 1's
  // include the beams of certified two-pass.
  std::uint64_t cells = 0;
  double time_ms = 0;
};

struct ClassStats {
  // The class's work: its samples, or with the exact intersection its voxel reads.
  std::uint64_t pixels = 0, samples = 0;
  friend bool operator==(const ClassStats&, const ClassStats&) = default;
};

// Two-pass growth: the pixels it marched, those that then hit, its rounds and time. Its samples
// are pass 2's, in the class of the pixel they served.
struct GrowthStats {
  std::uint64_t pixels = 0, hits = 0;
  int rounds = 0;
  double time_ms = 0;
};

// T's analysis (RenderSettings::analyze_aux), its CPU time, and what of it the frame waited for.
struct AnalysisStats {
  AuxAnalysis aux;
  double cpu_ms = 0, wait_ms = 0;
};

struct FrameStats {
  Backend backend = Backend::Cpu;
  std::string renderer;  // "cpu reference", the GL renderer string, or "WebGL2: " and the GPU
  // Why make_renderer chose this backend, e.g. why auto took the CPU; empty for a renderer
  // made by make_cpu_renderer or make_gl_renderer. A WebGL2 frame's: the page's choice.
  std::string backend_reason;
  std::string volume;    // the volume's source: a file or a built-in
  Method method = Method::Baseline;
  Intersect intersect = Intersect::Exact;
  int width = 0, height = 0, n = 1, threads = 1;
  int bricks = 0;  // GL: the bricks the volume is split into (1 when unbricked); 0 on the CPU
  double step = 0;
  // Pass 1 marches rays whole from the box entry: T's texels, or every pixel for the baseline
  // (two-pass at n = 1 is pass 1 alone). Pass 2 is two-pass's full-resolution pass.
  PassStats pass1, pass2;
  std::uint64_t samples_shading = 0;  // gradient fetches, the same for every method
  std::array<ClassStats, kPixelClassCount> classes{};
  std::uint64_t hit_pixels = 0;
  // Two-pass: pixels that hit although none of their cell's four texels did (traced only
  // because the ring around the cell saw a surface). Each shows a surface finer than T's grid.
  std::uint64_t rescued_pixels = 0;
  GrowthStats growth;
  // Skipping: the mode, the walk's steps (cells visited at every level), the time this frame
  // spent building the pyramid (0 when the volume had it) and the pyramid's size.
  SkipMode skip = SkipMode::None;
  std::uint64_t skip_cells_visited = 0;
  double skip_build_ms = 0;
  std::uint64_t skip_bytes = 0;
  // Certified two-pass: whether the frame was certified; the pixels it started past their
  // entry (or culled) by a certificate, those whose T prediction the certificate refused (a
  // surface T did not see), and those marched from their entry, by class.
  bool certified = false;
  std::uint64_t certified_pixels = 0, corrected_pixels = 0;
  std::array<std::uint64_t, kPixelClassCount> fallback_pixels{};
  double time_ms = 0;  // the whole frame, the pyramid's build included
  // GL: the time this frame spent uploading a new volume's voxels into textures (not in
  // time_ms: a still volume uploads once); 0 when the volume was there, and on the CPU.
  double upload_ms = 0;
  // GL: the time this frame spent uploading the volume given to Renderer::prefetch, after its
  // passes were dispatched (overlapping them; not in time_ms). The frame that draws that volume
  // then has upload_ms 0.
  double prefetch_ms = 0;
  std::optional<AnalysisStats> analysis;
  // Certified two-pass: pass 1's beams' walk steps (a part of pass1.cells; the rest are its
  // rays' walks, what a baseline would take per ray), and the cells their boxes covered.
  std::uint64_t beam_steps = 0, beam_cells = 0;
  // What an adaptive controller chose for the next frame: the method, and n for two-pass.
  int next_n = 0;
  Method next_method = Method::TwoPass;
  std::vector<int> auto_history;  // the n of each frame an adaptive settle rendered, 0: baseline
  std::optional<Comparison> comparison;
  // Against the true surface: this frame against the exact full traversal of the same view
  // (compare_with_exact, `--compare-exact`), whatever its intersection; 0 wrong pixels for
  // every exact method.
  std::optional<Fidelity> vs_exact;

  std::uint64_t samples() const { return pass1.samples + pass2.samples; }
  std::uint64_t reads() const { return pass1.reads + pass2.reads; }
  // Voxel values fetched, both intersections in one unit: the exact walk's reads, or 8 per
  // trilinear sample (marching, refining and shading).
  std::uint64_t voxel_reads() const {
    return intersect == Intersect::Exact ? reads() : 8 * (samples() + samples_shading);
  }
  std::uint64_t cell_tests() const { return pass1.cell_tests + pass2.cell_tests; }
};

// The `--stats` JSON object: flat keys as `isocast render --stats` writes them (README).
std::string to_json(const FrameStats& stats);
std::string to_json(const Fidelity& fidelity);  // psnr_db is null when the colours are identical

}  // namespace isocast
