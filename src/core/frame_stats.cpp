// The statistics every backend fills, as the JSON `--stats` writes.
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/stats_json.h"

namespace isocast {

nlohmann::ordered_json fidelity_json(const Fidelity& f) {
  nlohmann::ordered_json j;
  j["pixels"] = f.pixels;
  j["wrong_pixels"] = f.wrong_pixels;
  j["wrong_share"] = f.wrong_share;
  j["hit_miss_mismatch"] = f.hit_miss_mismatch;
  j["hit_miss_share"] = f.hit_miss_share();
  j["layer_mismatch"] = f.layer_mismatch;
  j["depth_mismatch"] = f.depth_mismatch;
  j["max_depth_error_steps"] = f.max_depth_error_steps;
  j["mean_depth_error_steps"] = f.mean_depth_error_steps;
  j["max_color_error"] = f.max_color_error;
  j["mean_color_error"] = f.mean_color_error;
  j["psnr_db"] =
      std::isinf(f.psnr_db) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(f.psnr_db);
  j["pixels_over_2"] = f.pixels_over_2;
  j["share_over_2"] = f.share_over_2;
  return j;
}

const char* method_name(Method m) {
  return m == Method::Baseline ? "baseline" : "twopass";
}

std::optional<Method> parse_method(const std::string& name) {
  for (Method m : {Method::Baseline, Method::TwoPass})
    if (name == method_name(m)) return m;
  return std::nullopt;
}

const char* skip_mode_name(SkipMode m) {
  return m == SkipMode::None ? "none" : "minmax";
}

std::optional<SkipMode> parse_skip_mode(const std::string& name) {
  for (SkipMode m : {SkipMode::None, SkipMode::MinMax})
    if (name == skip_mode_name(m)) return m;
  return std::nullopt;
}

const char* intersect_name(Intersect i) {
  return i == Intersect::Exact ? "exact" : "sampled";
}

std::optional<Intersect> parse_intersect(const std::string& name) {
  for (Intersect i : {Intersect::Exact, Intersect::Sampled})
    if (name == intersect_name(i)) return i;
  return std::nullopt;
}

const char* backend_name(Backend b) {
  switch (b) {
    case Backend::Cpu:
      return "cpu";
    case Backend::Gl:
      return "gl";
    case Backend::WebGl2:
      return "webgl2";
  }
  return "?";
}

const char* pixel_class_name(PixelClass c) {
  switch (c) {
    case PixelClass::Traced:
      return "traced";
    case PixelClass::Culled:
      return "culled";
    case PixelClass::Inner:
      return "inner";
    case PixelClass::Outline:
      return "outline";
    case PixelClass::LayerChange:
      return "layer_change";
    case PixelClass::Count:
      break;
  }
  return "?";
}

std::string to_json(const Fidelity& f) {
  return fidelity_json(f).dump(2);
}

std::string to_json(const FrameStats& s) {
  return stats_json(s).dump(2);
}

nlohmann::ordered_json stats_json(const FrameStats& s) {
  nlohmann::ordered_json j;
  j["backend"] = backend_name(s.backend);
  j["renderer"] = s.renderer;
  if (!s.backend_reason.empty()) j["backend_reason"] = s.backend_reason;
  j["method"] = method_name(s.method);
  j["intersect"] = intersect_name(s.intersect);
  j["width"] = s.width;
  j["height"] = s.height;
  j["n"] = s.n;
  j["threads"] = s.threads;
  if (s.bricks > 0) j["bricks"] = s.bricks;
  j["step"] = s.step;
  j["samples"] = s.samples();
  j["samples_pass1"] = s.pass1.samples;
  j["skip_cells_pass1"] = s.pass1.cells;
  j["samples_pass2"] = s.pass2.samples;
  j["samples_shading"] = s.samples_shading;
  j["voxel_reads"] = s.voxel_reads();
  j["reads"] = s.reads();
  j["reads_pass1"] = s.pass1.reads;
  j["reads_pass2"] = s.pass2.reads;
  j["cell_tests"] = s.cell_tests();
  j["cell_tests_pass1"] = s.pass1.cell_tests;
  j["cell_tests_pass2"] = s.pass2.cell_tests;
  j["hit_pixels"] = s.hit_pixels;
  j["rescued_pixels"] = s.rescued_pixels;
  j["grown_pixels"] = s.growth.pixels;
  j["grown_hits"] = s.growth.hits;
  j["growth_rounds"] = s.growth.rounds;
  j["skip"] = skip_mode_name(s.skip);
  j["skip_cells_visited"] = s.skip_cells_visited;
  j["skip_build_ms"] = s.skip_build_ms;
  j["upload_ms"] = s.upload_ms;
  j["prefetch_ms"] = s.prefetch_ms;
  j["skip_bytes"] = s.skip_bytes;
  j["certify"] = s.certified;
  if (s.certified) {
    j["certified_pixels"] = s.certified_pixels;
    j["corrected_pixels"] = s.corrected_pixels;
    nlohmann::ordered_json fallback;
    for (int i = 0; i < kPixelClassCount; ++i)
      fallback[pixel_class_name(PixelClass(i))] = s.fallback_pixels[i];
    j["fallback_pixels"] = fallback;
  }
  const double pixels = double(s.width) * double(s.height);
  j["samples_per_pixel"] = pixels > 0 ? double(s.samples()) / pixels : 0.0;
  j["reads_per_pixel"] = pixels > 0 ? double(s.reads()) / pixels : 0.0;
  nlohmann::ordered_json classes;
  for (int i = 0; i < kPixelClassCount; ++i)
    classes[pixel_class_name(PixelClass(i))] = {{"pixels", s.classes[i].pixels},
                                                {"samples", s.classes[i].samples}};
  j["classes"] = classes;
  j["time_ms"] = s.time_ms;
  j["time_pass1_ms"] = s.pass1.time_ms;
  j["time_pass2_ms"] = s.pass2.time_ms;
  j["time_growth_ms"] = s.growth.time_ms;
  if (s.analysis) {
    const AuxAnalysis& a = s.analysis->aux;
    j["aux"] = {{"texels", a.texels}, {"hits", a.hits}, {"lone", a.lone}, {"tooth", a.tooth},
                {"S", a.s}};
    j["analysis_ms"] = s.analysis->cpu_ms;
    j["analysis_wait_ms"] = s.analysis->wait_ms;
  }
  if (s.certified) {
    j["beam_steps"] = s.beam_steps;
    j["beam_cells"] = s.beam_cells;
  }
  if (s.next_n > 0) {
    j["next_n"] = s.next_n;
    j["next_method"] = method_name(s.next_method);
  }
  if (!s.volume.empty()) j["volume"] = s.volume;
  if (!s.auto_history.empty()) j["auto_history"] = s.auto_history;
  if (s.comparison) {
    const Comparison& c = *s.comparison;
    nlohmann::ordered_json f = fidelity_json(c.fidelity);
    f["baseline_reads"] = c.plain.baseline_reads;
    f["baseline_time_ms"] = c.plain.baseline_time_ms;
    f["speedup_reads"] = c.plain.reads;
    f["speedup_time"] = c.plain.time;
    if (c.skipping)
      f["vs_skip"] = {{"baseline_reads", c.skipping->baseline_reads},
                      {"baseline_time_ms", c.skipping->baseline_time_ms},
                      {"speedup_reads", c.skipping->reads},
                      {"speedup_time", c.skipping->time}};
    j["fidelity"] = f;
  }
  if (s.vs_exact) j["fidelity"]["vs_exact"] = fidelity_json(*s.vs_exact);
  return j;
}

}  // namespace isocast
