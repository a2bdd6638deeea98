#include "isocast/sequence.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/minmax_pyramid.h"
#include "core/stats_json.h"
#include "isocast/error.h"

namespace isocast {

std::optional<SequenceKind> parse_sequence_kind(const std::string& name) {
  if (name == "orbit") return SequenceKind::Orbit;
  if (name == "zoom") return SequenceKind::Zoom;
  if (name == "isosweep") return SequenceKind::IsoSweep;
  if (name == "animated") return SequenceKind::Animated;
  if (name == "time") return SequenceKind::Time;
  return std::nullopt;
}

const char* sequence_kind_name(SequenceKind k) {
  switch (k) {
    case SequenceKind::Orbit:
      return "orbit";
    case SequenceKind::Zoom:
      return "zoom";
    case SequenceKind::IsoSweep:
      return "isosweep";
    case SequenceKind::Animated:
      return "animated";
    case SequenceKind::Time:
      return "time";
  }
  return "?";
}

SequenceStep sequence_step(const SequenceSpec& spec, int i) {
  // Phase 0..1 over the sequence; the zoom and the sweep go there and back.
  const double u = spec.frames > 1 ? double(i) / (spec.frames - 1) : 0;
  const double there_and_back = std::sin(std::numbers::pi * u);
  SequenceStep step{spec.camera, spec.surfaces};
  switch (spec.kind) {
    case SequenceKind::Orbit:
      step.camera.azimuth_deg += 360.0 * i / spec.frames;
      break;
    case SequenceKind::Zoom:
      step.camera.zoom *= std::pow(spec.zoom_max, there_and_back);
      break;
    case SequenceKind::IsoSweep:
      step.surfaces[0].value = spec.iso_from + (spec.iso_to - spec.iso_from) * there_and_back;
      break;
    case SequenceKind::Time:
      if (spec.orbit) step.camera.azimuth_deg += 360.0 * i / spec.frames;
      break;
    case SequenceKind::Animated:
      break;
  }
  return step;
}

std::vector<SequenceFrame> run_sequence(Renderer& renderer, const SequenceSpec& spec,
                                        const SequenceOptions& options) {
  if (spec.frames < 1) throw InputError("a sequence needs at least one frame");
  if (spec.surfaces.empty()) throw InputError("a sequence needs an isosurface");
  const bool has_volume = spec.kind == SequenceKind::Animated ? bool(spec.animated_volume)
                          : spec.kind == SequenceKind::Time   ? spec.series != nullptr
                                                              : spec.volume != nullptr;
  if (!has_volume)
    throw InputError(std::string("the ") + sequence_kind_name(spec.kind) +
                     " sequence has no volume to render");
  if (spec.kind == SequenceKind::Time && !spec.loop && spec.frames > spec.series->steps())
    throw InputError(spec.series->source() + ": " + std::to_string(spec.frames) +
                     " frames of a series of " + std::to_string(spec.series->steps()) +
                     " steps: play it in a loop (--loop) or ask for fewer frames");
  std::optional<StepStream> stream;
  if (spec.kind == SequenceKind::Time) {
    StreamOptions so = spec.stream;
    so.loop = spec.loop;
    if (spec.pyramid_ahead && needs_pyramid(options.settings)) {
      const std::vector<int> cells = options.settings.skip_cells;
      // Two threads: a step's pyramid (512^3 floats: about 50 ms) stays well under a frame.
      so.prepare = [cells](const Volume& v) { cached_minmax_pyramid(v, cells, 2); };
    }
    stream.emplace(*spec.series, std::move(so));
  }
  AdaptiveRenderer adaptive(renderer, options.controller);
  std::vector<SequenceFrame> out;
  Volume animated;
  for (int i = 0; i < spec.frames; ++i) {
    const SequenceStep step = sequence_step(spec, i);
    SequenceFrame rec;
    rec.index = i;
    RenderSettings s = options.settings;
    s.surfaces = step.surfaces;
    const Volume* volume = spec.volume;
    if (spec.kind == SequenceKind::Animated) {
      animated = spec.animated_volume(i);
      volume = &animated;
    } else if (stream) {
      StreamedStep got = stream->get(i % spec.series->steps());
      rec.time_step = got.step;
      rec.read_ms = got.read_ms;
      rec.pyramid_ms = got.prepare_ms;
      rec.wait_ms = got.wait_ms;
      rec.read_ahead = got.read_ahead;
      animated = std::move(got.volume);
      volume = &animated;
      const StreamStats st = stream->stats();
      rec.cache_bytes = st.held_bytes;
      rec.cache_limit = st.limit_bytes;
    }
    // The next frame's step, when it has been read, goes to the GPU while this one draws.
    if (stream && i + 1 < spec.frames)
      if (const auto next = stream->ready((i + 1) % spec.series->steps())) renderer.prefetch(*next);
    rec.iso = s.surfaces[0].value;
    rec.azimuth = step.camera.azimuth_deg;
    rec.zoom = step.camera.zoom;
    const Camera camera = make_orbit_camera(*volume, step.camera);
    Frame f;
    if (options.n == 0) {
      f = adaptive.render(*volume, camera, s);
    } else {
      s.method = Method::TwoPass;
      s.n = options.n;
      s.analyze_aux = true;  // S is recorded for fixed n too, to compare with the controller's
      f = renderer.render(*volume, camera, s);
    }
    rec.stats = f.stats;
    if (options.compare_baseline)
      rec.stats.comparison = compare_with_baselines(renderer, *volume, camera, s, f);
    if (options.on_frame) options.on_frame(rec, f);
    out.push_back(std::move(rec));
  }
  return out;
}

SequenceSummary summarize(const std::vector<SequenceFrame>& frames) {
  SequenceSummary s;
  for (const auto& f : frames) {
    s.time_ms += f.stats.time_ms;
    s.samples += f.stats.samples();
    s.voxel_reads += f.stats.voxel_reads();
    const Fidelity fid = f.stats.comparison ? f.stats.comparison->fidelity : Fidelity{};
    s.wrong_total += fid.wrong_pixels;
    s.wrong_worst = std::max(s.wrong_worst, fid.wrong_pixels);
    s.hit_miss_total += fid.hit_miss_mismatch;
    s.hit_miss_worst = std::max(s.hit_miss_worst, fid.hit_miss_mismatch);
    s.mean_n += f.stats.n;
  }
  if (!frames.empty()) s.mean_n /= double(frames.size());
  return s;
}

std::string sequence_csv(const std::vector<SequenceFrame>& frames) {
  std::ostringstream o;
  o << "frame,iso,azimuth,zoom,n,next_n,S,lone,tooth,samples,samples_pass1,samples_pass2,"
       "time_ms,time_pass1_ms,time_pass2_ms,time_growth_ms,grown_hits,analysis_ms,analysis_wait_ms,"
       "wrong_pixels,hit_miss,layer_mismatch,depth_mismatch,"
       "psnr_db,baseline_reads,baseline_time_ms,skip_baseline_reads,skip_baseline_time_ms,"
       "skip_build_ms,skip_cells_visited,intersect,method,voxel_reads,"
       "time_step,read_ms,pyramid_ms,wait_ms,upload_ms,prefetch_ms,cache_bytes,cache_limit\n";
  for (const auto& f : frames) {
    const FrameStats& s = f.stats;
    const AnalysisStats a = s.analysis.value_or(AnalysisStats{});
    const Comparison c = s.comparison.value_or(Comparison{});
    o << f.index << "," << f.iso << "," << f.azimuth << "," << f.zoom << "," << s.n << ","
      << s.next_n << "," << a.aux.s << "," << a.aux.lone << "," << a.aux.tooth << ","
      << s.samples() << "," << s.pass1.samples << "," << s.pass2.samples << "," << s.time_ms << ","
      << s.pass1.time_ms << "," << s.pass2.time_ms << "," << s.growth.time_ms << ","
      << s.growth.hits << "," << a.cpu_ms << "," << a.wait_ms << ","
      << c.fidelity.wrong_pixels << "," << c.fidelity.hit_miss_mismatch << ","
      << c.fidelity.layer_mismatch << "," << c.fidelity.depth_mismatch << ","
      << (std::isinf(c.fidelity.psnr_db) ? 999.0 : c.fidelity.psnr_db) << ","
      << c.plain.baseline_reads << "," << c.plain.baseline_time_ms << ","
      << (c.skipping ? c.skipping->baseline_reads : 0) << ","
      << (c.skipping ? c.skipping->baseline_time_ms : 0) << "," << s.skip_build_ms << ","
      << s.skip_cells_visited << "," << intersect_name(s.intersect) << ","
      << method_name(s.method) << "," << s.voxel_reads() << "," << f.time_step << ","
      << f.read_ms << "," << f.pyramid_ms << "," << f.wait_ms << "," << s.upload_ms << ","
      << s.prefetch_ms << "," << f.cache_bytes << "," << f.cache_limit << "\n";
  }
  return o.str();
}

std::string sequence_json(const std::vector<SequenceFrame>& frames, const std::string& kind,
                          const std::string& n) {
  const SequenceSummary sum = summarize(frames);
  nlohmann::ordered_json j;
  j["volume"] = frames.empty() ? "" : frames.front().stats.volume;
  j["kind"] = kind;
  j["n"] = n;
  j["backend"] = frames.empty() ? "" : backend_name(frames.front().stats.backend);
  j["summary"] = {{"time_ms", sum.time_ms},
                  {"samples", sum.samples},
                  {"voxel_reads", sum.voxel_reads},
                  {"wrong_total", sum.wrong_total},
                  {"wrong_worst", sum.wrong_worst},
                  {"hit_miss_total", sum.hit_miss_total},
                  {"hit_miss_worst", sum.hit_miss_worst},
                  {"mean_n", sum.mean_n}};
  j["frames"] = nlohmann::ordered_json::array();
  for (const auto& f : frames) {
    nlohmann::ordered_json fr = stats_json(f.stats);
    fr["frame"] = f.index;
    fr["iso"] = f.iso;
    fr["azimuth"] = f.azimuth;
    fr["zoom"] = f.zoom;
    if (f.time_step >= 0) {
      fr["time_step"] = f.time_step;
      fr["read_ms"] = f.read_ms;
      fr["pyramid_ms"] = f.pyramid_ms;
      fr["wait_ms"] = f.wait_ms;
      fr["read_ahead"] = f.read_ahead;
      fr["cache_bytes"] = f.cache_bytes;
      fr["cache_limit"] = f.cache_limit;
    }
    j["frames"].push_back(fr);
  }
  return j.dump(2);
}

}  // namespace isocast
