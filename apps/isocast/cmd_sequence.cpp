// `isocast sequence`: renders a frame sequence (orbit, zoom, isovalue sweep, animated volume,
// the steps of a time series) with a fixed n or the adaptive controller, and records every frame
// against its baseline.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/io.h"
#include "isocast/sequence.h"
#include "method_options.h"
#include "option_checks.h"
#include "stderr_progress.h"
#include "volume_options.h"
#include "volume_source.h"

namespace isocast::cli {
namespace {

struct SequenceCliOptions {
  VolumeOptions volume;
  std::string volume_spec = "builtin:metaballs", volume_positional;
  std::string kind = "orbit", size = "512x512", view;
  std::string n_text = "auto", backend = "auto", csv, json, frames_dir;
  std::string method = "auto";  // with --n auto: "auto" lets the controller take the baseline
  int builtin_size = 96, frames = 72;
  std::vector<std::string> iso;
  std::vector<double> sweep;  // iso from, to
  double zoom_max = 3;
  bool no_compare = false;
  bool loop = false, orbit = false;  // --kind time
  int read_ahead = 2;
  std::string pyramid = "reader";
  CameraParams camera;
  RenderSettings settings;
  RendererOptions backend_options;
  MethodOptions method_options;
};

// The time sequence's totals: how fast the steps played, and where a step's time went.
void print_time_summary(const std::vector<SequenceFrame>& frames, double wall_ms) {
  double read = 0, pyramid = 0, wait = 0, upload = 0, ahead_upload = 0, render = 0;
  std::size_t peak = 0, limit = 0;
  int ahead = 0;
  for (const SequenceFrame& f : frames) {
    read += f.read_ms, pyramid += f.pyramid_ms, wait += f.wait_ms;
    upload += f.stats.upload_ms, ahead_upload += f.stats.prefetch_ms, render += f.stats.time_ms;
    peak = std::max(peak, f.cache_bytes), limit = f.cache_limit;
    ahead += f.read_ahead;
  }
  const double n = double(frames.size());
  std::printf("played %zu steps in %.0f ms: %.2f steps/s; per step: render %.1f ms, read %.1f ms "
              "and pyramid %.1f ms (on the reading thread, %d of %zu read ahead), waited %.1f ms, "
              "upload %.1f ms waited and %.1f ms ahead (GL, beside the frame before); cache held "
              "at most %.1f MiB of its %.1f MiB\n",
              frames.size(), wall_ms, 1000 * n / wall_ms, render / n, read / n, pyramid / n, ahead,
              frames.size(), wait / n, upload / n, ahead_upload / n, double(peak) / (1 << 20),
              double(limit) / (1 << 20));
}

int run(SequenceCliOptions& o, const CLI::App& command) {
  take_volume_argument(command, o.volume_spec, o.volume_positional);
  SequenceSpec spec;
  spec.kind = *parse_sequence_kind(o.kind);
  spec.frames = o.frames;
  spec.zoom_max = o.zoom_max;
  parse_size(o.size, o.camera.width, o.camera.height);
  apply_view(o.camera, o.view);
  spec.camera = o.camera;

  const LoadOptions load = to_load_options(o.volume);
  OpenedVolume opened = open_volume(o.volume_spec, load, o.builtin_size, o.volume.builtin_steps);
  for (const auto& text : o.iso) spec.surfaces.push_back(parse_surface(text));
  if (spec.surfaces.empty()) spec.surfaces = opened.default_surfaces();
  if (spec.kind == SequenceKind::Time) {
    spec.series = &opened.series;
    spec.loop = o.loop;
    spec.orbit = o.orbit;
    spec.stream.memory_limit = load.memory_limit;
    spec.stream.read_ahead = o.read_ahead;
    spec.pyramid_ahead = o.pyramid == "reader";
    if (command.count("--frames") == 0) spec.frames = o.frames = int(opened.series.steps());
  } else if (spec.kind == SequenceKind::Animated) {
    const auto builtin = builtin_name(o.volume_spec);
    if (!builtin)
      throw InputError("--kind animated needs an animated built-in, e.g. builtin:metaballs");
    const std::string name = *builtin;
    spec.animated_volume = [&, name](int i) {
      return make_builtin(name, o.builtin_size, double(i) / o.frames).volume;
    };
  } else {
    spec.volume = &opened.volume;
  }
  if (spec.kind == SequenceKind::IsoSweep) {
    if (o.sweep.size() == 2) {
      spec.iso_from = o.sweep[0], spec.iso_to = o.sweep[1];
    } else {  // from the isovalue a quarter of the way to the volume's maximum
      spec.iso_from = spec.surfaces[0].value;
      const ValueRange r = opened.volume.range();
      spec.iso_to = spec.iso_from + 0.25 * (r.max - spec.iso_from);
    }
  }
  // An animated volume's values change from frame to frame; the others' are those opened.
  if (spec.kind != SequenceKind::Animated && spec.kind != SequenceKind::Time) {
    std::vector<Surface> shown = spec.surfaces;
    if (spec.kind == SequenceKind::IsoSweep) {  // surface 1 takes the sweep's values
      shown[0].value = spec.iso_from;
      shown.push_back({spec.iso_to, shown[0].color});
    }
    warn_empty_surfaces(opened.volume, shown);
  }

  SequenceOptions opts;
  apply_method_options(o.method_options, o.settings);
  check_step(opened.volume, o.settings);
  opts.settings = o.settings;
  opts.compare_baseline = !o.no_compare;
  opts.n = parse_n(o.n_text);  // 0: the adaptive controller
  opts.controller.choose_method = o.method == "auto";
  if (!o.frames_dir.empty()) std::filesystem::create_directories(o.frames_dir);
  const bool tty = stderr_is_tty();
  opts.on_frame = [&](const SequenceFrame& r, const Frame& f) {
    const double s = r.stats.analysis ? r.stats.analysis->aux.s : 0;
    const std::uint64_t wrong =
        r.stats.comparison ? r.stats.comparison->fidelity.wrong_pixels : 0;
    // A terminal redraws one line in place; a log gets a whole line a frame.
    std::fprintf(stderr, "%sframe %3d/%d  n=%2d  S=%.5f  %7.1f ms  %llu voxel reads  wrong %llu",
                 tty ? "\r" : "", r.index + 1, o.frames, r.stats.n, s, r.stats.time_ms,
                 static_cast<unsigned long long>(r.stats.voxel_reads()),
                 static_cast<unsigned long long>(wrong));
    if (r.time_step >= 0)
      std::fprintf(stderr, "  step %lld  read %.1f ms  pyramid %.1f ms  waited %.1f ms",
                   static_cast<long long>(r.time_step), r.read_ms, r.pyramid_ms, r.wait_ms);
    std::fprintf(stderr, tty ? " " : "\n");
    if (!o.frames_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%04d.png", r.index);
      write_image(o.frames_dir + name, f.color);
    }
  };

  auto renderer = open_renderer(o.backend, o.backend_options);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SequenceFrame> frames = run_sequence(*renderer, spec, opts);
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (tty) std::fprintf(stderr, "\n");
  const SequenceSummary sum = summarize(frames);
  // The work in the intersection's own unit, as `render` prints it.
  const bool exact = !frames.empty() && frames.front().stats.intersect == Intersect::Exact;
  std::printf(
      "%s %s, %d frames %s, n=%s (mean %.2f): %.0f ms total, %llu %s, wrong pixels "
      "%llu total, %llu in the worst frame (hit/miss %llu total)\n",
      opened.volume.source.c_str(), o.kind.c_str(), o.frames, o.size.c_str(), o.n_text.c_str(),
      sum.mean_n, sum.time_ms,
      static_cast<unsigned long long>(exact ? sum.voxel_reads : sum.samples),
      exact ? "voxel reads" : "samples",
      static_cast<unsigned long long>(sum.wrong_total),
      static_cast<unsigned long long>(sum.wrong_worst),
      static_cast<unsigned long long>(sum.hit_miss_total));
  if (spec.kind == SequenceKind::Time) print_time_summary(frames, wall_ms);
  if (!o.csv.empty()) write_text(o.csv, sequence_csv(frames));
  if (!o.json.empty()) write_text(o.json, sequence_json(frames, o.kind, o.n_text) + "\n");
  return 0;
}

}  // namespace

Action add_sequence_command(CLI::App& app) {
  auto o = std::make_shared<SequenceCliOptions>();
  CLI::App* c = app.add_subcommand(
      "sequence",
      "Render a frame sequence with fixed or adaptive n, each frame against its baseline");
  add_volume_argument(*c, o->volume_spec, o->volume_positional,
                      "Volume file, a series, or builtin:NAME");
  integer_in(
      c->add_option("--builtin-size", o->builtin_size, "Voxels per axis of a built-in volume"), 8,
      1024)
      ->capture_default_str();
  add_volume_options(*c, o->volume);
  c->add_option("--method", o->method,
                "With --n auto: auto (the controller also takes the skipping baseline where it "
                "is cheaper) or twopass (two-pass on every frame)")
      ->check(CLI::IsMember({"auto", "twopass"}))
      ->capture_default_str();
  c->add_option("--kind", o->kind,
                "orbit, zoom, isosweep, animated, or time (plays the steps of a 4-D file, a "
                "series of files or a moving built-in, one a frame)")
      ->check(CLI::IsMember({"orbit", "zoom", "isosweep", "animated", "time"}))
      ->capture_default_str();
  c->add_flag("--loop", o->loop, "--kind time: play the steps again and again over --frames");
  c->add_flag("--orbit", o->orbit, "--kind time: turn the camera through 360 degrees as well");
  integer_in(c->add_option("--read-ahead", o->read_ahead,
                           "--kind time: steps read ahead on the reading thread"),
             0, 64)
      ->capture_default_str();
  c->add_option("--pyramid", o->pyramid,
                "--kind time: build each step's min-max pyramid on the reading thread (reader) "
                "or in the frame that draws it (frame)")
      ->check(CLI::IsMember({"reader", "frame"}))
      ->capture_default_str();
  integer_in(c->add_option("--frames", o->frames, "Frames (--kind time: the series' steps)"), 1,
             100000)
      ->capture_default_str();
  c->add_option("--iso", o->iso, "Isosurface VALUE[:RRGGBB[:OPACITY]], repeatable")
      ->allow_extra_args(false);
  c->add_option("--sweep", o->sweep, "Isovalue sweep: FROM TO (surface 1 goes there and back)")
      ->expected(2);
  number_in(c->add_option("--zoom-max", o->zoom_max, "Zoom sequence: largest zoom"), 1.0, 100.0)
      ->capture_default_str();
  c->add_option("--size", o->size, "Image size WxH")->capture_default_str();
  c->add_option("--view", o->view, "Anatomical view preset to start from")
      ->check(CLI::IsMember({"anterior", "posterior", "left", "right", "superior", "inferior"}));
  c->add_option("--azimuth", o->camera.azimuth_deg, "Start azimuth, degrees");
  number_in(c->add_option("--elevation", o->camera.elevation_deg, "Elevation, degrees"), -90.0,
            90.0);
  c->add_option("--n", o->n_text, "Fixed n 1..64, or auto")->capture_default_str();
  positive_number(c->add_option("--step", o->settings.step, "Sample step in mm"));
  c->add_flag("!--no-growth", o->settings.growth,
              "Two-pass: skip growth, the search again of missed pixels next to a hit");
  add_method_options(*c, o->method_options);
  integer_in(c->add_option("--threads", o->backend_options.cpu.threads, "CPU threads (0: all)"), 0,
             1024);
  c->add_option("--backend", o->backend, "cpu, gl or auto")
      ->check(CLI::IsMember({"cpu", "gl", "auto"}))
      ->capture_default_str();
  c->add_flag("--no-compare", o->no_compare, "Skip the baseline render of every frame");
  c->add_option("--csv", o->csv, "Per-frame CSV");
  c->add_option("--json", o->json, "Per-frame JSON with a summary");
  c->add_option("--frames-dir", o->frames_dir, "Also write every frame as PNG here");
  return [o, c] { return run(*o, *c); };
}

}  // namespace isocast::cli
