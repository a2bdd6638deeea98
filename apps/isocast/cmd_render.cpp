// `isocast render`: one frame of one volume, to PNG or JPEG, with statistics and optional fidelity
// against the baseline.
#include <algorithm>
#include <cstdio>
#include <cmath>

#include "commands.h"
#include "distributed/distributed_render.h"
#include "isocast/builtin.h"
#include "isocast/adaptive.h"
#include "isocast/error.h"
#include "isocast/fidelity.h"
#include "isocast/io.h"
#include "isocast/view.h"
#include "method_options.h"
#include "option_checks.h"
#include "stderr_progress.h"
#include "volume_options.h"
#include "volume_source.h"

namespace isocast::cli {
namespace {

struct RenderOptions {
  VolumeOptions volume;
  std::string volume_spec = "builtin:torus", volume_positional;
  int builtin_size = 128;
  std::vector<std::string> iso;
  std::string size = "512x512", view, background = "000000", method = method_name(RenderSettings{}.method), backend = "auto";
  CameraParams camera;
  RenderSettings settings;
  std::string out = "isocast.png", depth, stats, classes, aux, diff;
  bool compare_baseline = false;
  bool compare_exact = false;
  std::string n_text = kDefaultAdaptiveN ? "auto" : std::to_string(RenderSettings{}.n);
  int auto_frames = 8;
  RendererOptions backend_options;
  MethodOptions method_options;
  std::string view_file;
  bool distributed = false;
  const CLI::App* command = nullptr;  // to ask which options were given explicitly
};

// --view-file: the saved view sets what the options default to; an option given on the command
// line replaces the field it names (--view PRESET both angles, plus --azimuth/--elevation).
void apply_view_file(RenderOptions& o) {
  const SavedView v = read_view_file(o.view_file);
  auto given = [&](const char* option) { return o.command->count(option) > 0; };
  if (!given("--volume") && !given("volume") && !v.volume.empty()) o.volume_spec = v.volume;
  if (!given("--builtin-size")) o.builtin_size = v.builtin_size;
  CameraParams& c = o.camera;
  if (!given("--azimuth") && !given("--view")) c.azimuth_deg = v.camera.azimuth_deg;
  if (!given("--elevation") && !given("--view")) c.elevation_deg = v.camera.elevation_deg;
  if (!given("--zoom")) c.zoom = v.camera.zoom;
  if (!given("--fov")) c.fov_deg = v.camera.fov_deg;
  if (!given("--ortho")) c.orthographic = v.camera.orthographic;
  if (!given("--size"))
    o.size = std::to_string(v.camera.width) + "x" + std::to_string(v.camera.height);
  if (!given("--iso")) o.settings.surfaces = v.surfaces;
  if (!given("--method")) o.method = method_name(v.method);
  if (!given("--n")) o.n_text = v.n == 0 ? "auto" : std::to_string(v.n);
  if (!given("--no-growth")) o.settings.growth = v.growth;
  if (!given("--skip")) o.method_options.skip = skip_mode_name(v.skip);
  if (!given("--certify")) o.method_options.certify = v.certify ? "on" : "off";
  if (!given("--intersect")) o.method_options.intersect = intersect_name(v.intersect);
}

// The settings the options give, before any volume is opened.
void parse_settings(RenderOptions& o) {
  RenderSettings& rs = o.settings;
  for (const auto& text : o.iso) rs.surfaces.push_back(parse_surface(text));
  rs.background = parse_rgb(o.background, "--background");
  rs.method = *parse_method(o.method);  // CLI11 checked the name
  apply_method_options(o.method_options, rs);
  parse_size(o.size, o.camera.width, o.camera.height);
  apply_view(o.camera, o.view);
}

// --distributed: this process is one rank of an MPI job (distributed/distributed_render.h).
int run_distributed_render(RenderOptions& o) {
  for (const char* option :
       {"--compare-baseline", "--compare-exact", "--diff", "--classes", "--aux"})
    if (o.command->count(option) > 0)
      throw InputError(std::string(option) + " is not available with --distributed: no rank "
                       "holds the whole volume");
  if (o.backend == "gl")
    throw InputError("--distributed runs on the cpu backend (--backend cpu or auto)");
  parse_settings(o);
  DistributedJob job;
  job.volume_spec = o.volume_spec;
  job.builtin_size = o.builtin_size;
  job.load = to_load_options(o.volume);
  job.settings = o.settings;
  job.camera = o.camera;
  job.n_auto = o.n_text == "auto";
  job.choose_method = o.command->count("--method") == 0;  // as one process's controller
  job.settings.n = job.n_auto ? RenderSettings{}.n : parse_n(o.n_text);
  job.auto_frames = o.auto_frames;
  job.cpu = o.backend_options.cpu;
  job.out = o.out;
  job.depth = o.depth;
  job.stats = o.stats;
  return run_distributed(job);
}

int run(RenderOptions& o) {
  take_volume_argument(*o.command, o.volume_spec, o.volume_positional);
  // An image name of no format we write is refused before anything is read or rendered.
  for (const std::string* image : {&o.out, &o.classes, &o.aux, &o.diff})
    if (!image->empty()) image_format(*image);
  if (!o.view_file.empty()) apply_view_file(o);
  if (o.distributed) return run_distributed_render(o);
  if (o.builtin_size > kMaxBuiltinSize)
    throw InputError("--builtin-size " + std::to_string(o.builtin_size) + ": at most " +
                     std::to_string(kMaxBuiltinSize) + " in one process (up to " +
                     std::to_string(kMaxBuiltinBrickedSize) + " with --distributed)");
  const bool compare = o.compare_baseline || !o.diff.empty();
  // Loading, the render (every frame --n auto settles over), writing, the baseline.
  Progress progress("render", 3 + compare + o.compare_exact, 0,
                    stderr_progress(Progress::Output::Off));
  progress.note("loading " + o.volume_spec);
  LoadOptions load = to_load_options(o.volume);
  load.progress = progress.files("loading " + o.volume_spec);
  OpenedVolume opened = open_volume(o.volume_spec, load, o.builtin_size, o.volume.builtin_steps);
  RenderSettings& rs = o.settings;
  parse_settings(o);
  if (rs.surfaces.empty()) rs.surfaces = opened.default_surfaces();
  check_step(opened.volume, rs);
  progress.clear();
  warn_empty_surfaces(opened.volume, rs.surfaces);

  const Camera camera = make_orbit_camera(opened.volume, o.camera);
  const std::string image = std::to_string(o.camera.width) + "x" + std::to_string(o.camera.height);
  auto renderer = open_renderer(o.backend, o.backend_options);
  Frame frame;
  if (o.n_text == "auto" && rs.method == Method::TwoPass) {
    progress.advance(0, "rendering " + image + " twopass, n auto: frame 1");
    // The controller also weighs the skipping baseline, unless --method asked for two-pass.
    ControllerParams controller;
    controller.choose_method = o.command->count("--method") == 0;
    AdaptiveRenderer adaptive(*renderer, controller);
    int frames = 0;
    frame = adaptive.settle(opened.volume, camera, rs, o.auto_frames, nullptr, [&](const Frame& f) {
      ++frames;
      progress.note("rendering " + image + " twopass, n auto: frame " + std::to_string(frames + 1) +
                        " (n=" + std::to_string(f.stats.next_n) + ")",
                    double(frames) / o.auto_frames);
    });
    rs.method = frame.stats.method;
    rs.n = frame.stats.n;
  } else {
    rs.n = o.n_text == "auto" ? RenderSettings{}.n : parse_n(o.n_text);  // baseline: unused
    progress.advance(0, "rendering " + image + " " + method_name(rs.method) +
                            (rs.method == Method::TwoPass ? " n=" + o.n_text : ""));
    frame = renderer->render(opened.volume, camera, rs);
  }
  progress.advance(0, "writing " + o.out);
  write_image(o.out, frame.color);
  if (!o.depth.empty()) write_depth(o.depth, frame.depth);
  if (!o.classes.empty()) write_image(o.classes, class_image(frame));
  if (!o.aux.empty()) {
    if (frame.aux_depth.empty()) throw InputError("--aux needs --method twopass");
    write_image(o.aux, aux_image(frame));
  }

  FrameStats& s = frame.stats;
  // A step of a series is named with its step: "scan.nii.gz step 3".
  if (opened.series.steps() > 1) s.volume = opened.series.step_source(o.volume.time_step);
  const std::string where =
      s.backend == Backend::Cpu ? "cpu, " + std::to_string(s.threads) + " threads" : s.renderer;
  progress.clear();
  const bool exact = s.intersect == Intersect::Exact;
  const std::uint64_t work = exact ? s.reads() : s.samples();
  std::printf("%s: %dx%d %s %s n=%d, %llu %s (%.1f per pixel), %.1f ms on %s -> %s\n",
              s.volume.c_str(), s.width, s.height, intersect_name(s.intersect),
              method_name(s.method), s.n, static_cast<unsigned long long>(work),
              exact ? "voxel reads" : "samples", double(work) / (double(s.width) * s.height),
              s.time_ms, where.c_str(), o.out.c_str());

  if (compare) {
    Frame plain;
    progress.advance(0, "rendering " + image + " baselines, to compare");
    s.comparison = compare_with_baselines(*renderer, opened.volume, camera, rs, frame, &plain);
    const Comparison& c = *s.comparison;
    const Fidelity& f = c.fidelity;
    progress.clear();
    std::printf(
        "fidelity vs baseline: %llu wrong pixels (%.4f%%; %llu hit/miss, %llu layer, %llu too deep, "
        "%llu colour over 2/255; max depth error %.3f steps, PSNR %s dB); speed-up %.2fx "
        "voxel reads, %.2fx time",
        static_cast<unsigned long long>(f.wrong_pixels), 100 * f.wrong_share,
        static_cast<unsigned long long>(f.hit_miss_mismatch),
        static_cast<unsigned long long>(f.layer_mismatch),
        static_cast<unsigned long long>(f.depth_mismatch),
        static_cast<unsigned long long>(f.pixels_over_2), f.max_depth_error_steps,
        std::isinf(f.psnr_db) ? "inf" : number_text(f.psnr_db).c_str(), c.plain.reads,
        c.plain.time);
    if (c.skipping)
      std::printf(" (over the skipping baseline %.2fx voxel reads, %.2fx time)", c.skipping->reads,
                  c.skipping->time);
    std::printf("\n");
    if (!o.diff.empty()) write_image(o.diff, difference_image(frame, plain));
  }
  if (o.compare_exact) {
    progress.advance(0, "rendering the exact surface, to compare");
    s.vs_exact = compare_with_exact(*renderer, opened.volume, camera, rs, frame);
    const Fidelity& f = *s.vs_exact;
    progress.clear();
    std::printf("fidelity vs the exact surface: %llu wrong pixels (%.4f%%; %llu hit/miss, %llu "
                "layer, %llu too deep, %llu colour over 2/255)\n",
                static_cast<unsigned long long>(f.wrong_pixels), 100 * f.wrong_share,
                static_cast<unsigned long long>(f.hit_miss_mismatch),
                static_cast<unsigned long long>(f.layer_mismatch),
                static_cast<unsigned long long>(f.depth_mismatch),
                static_cast<unsigned long long>(f.pixels_over_2));
  }
  if (!o.stats.empty()) write_text(o.stats, to_json(s) + "\n");
  return 0;
}

}  // namespace

Action add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* c =
      app.add_subcommand("render", "Render one frame of a volume's isosurfaces to PNG or JPEG");
  add_volume_argument(*c, o->volume_spec, o->volume_positional,
                      "Volume file (NRRD, MetaImage, NIfTI, DICOM, raw), a series, or "
                      "builtin:NAME");
  integer_in(
      c->add_option("--builtin-size", o->builtin_size,
                    "Voxels per axis of a built-in volume (up to 1024; 2048 with --distributed)"),
      8, kMaxBuiltinBrickedSize)
      ->capture_default_str();
  add_volume_options(*c, o->volume);
  c->add_option("--iso", o->iso,
                "Isosurface VALUE[:RRGGBB[:OPACITY]], repeatable; "
                "default: the built-in's own or a suggested value")
      ->allow_extra_args(false);
  c->add_option("--size", o->size, "Image size WxH")->capture_default_str();
  c->add_option("--view-file", o->view_file,
                "A saved view (JSON, from `isocast view`): volume, camera, surfaces, method and "
                "n; options given here replace its values");
  o->command = c;
  c->add_option("--view", o->view, "Anatomical view preset; --azimuth/--elevation turn from it")
      ->check(CLI::IsMember({"anterior", "posterior", "left", "right", "superior", "inferior"}));
  c->add_option("--azimuth", o->camera.azimuth_deg,
                "Degrees about the superior axis (0: anterior)");
  number_in(c->add_option("--elevation", o->camera.elevation_deg, "Degrees towards superior"),
            -90.0, 90.0);
  number_in(c->add_option("--zoom", o->camera.zoom, "Magnification, 1 frames the volume"), 0.01,
            1000.0)
      ->capture_default_str();
  number_in(c->add_option("--fov", o->camera.fov_deg, "Vertical field of view, degrees"), 1.0,
            170.0)
      ->capture_default_str();
  c->add_flag("--ortho", o->camera.orthographic, "Orthographic projection");
  positive_number(c->add_option("--step", o->settings.step,
                                "Sample step in mm (default: half the smallest spacing)"));
  integer_in(
      c->add_option("--refine", o->settings.refine_iterations, "Bisection steps per crossing"), 0,
      kMaxRefineIterations)
      ->capture_default_str();
  c->add_option("--background", o->background, "Background colour RRGGBB")->capture_default_str();
  c->add_option("--method", o->method, "baseline or twopass")
      ->check(CLI::IsMember({"baseline", "twopass"}))
      ->capture_default_str();
  c->add_option("--n", o->n_text,
                "Two-pass reduction factor 1..64, or auto (the adaptive "
                "controller, settling over up to --auto-frames frames)")
      ->capture_default_str();
  integer_in(c->add_option("--auto-frames", o->auto_frames, "Frames --n auto may render to settle"),
             1, 100)
      ->capture_default_str();
  c->add_option("--cull-footprint", o->settings.cull_footprint,
                "Texels per side read before culling a pixel: 2 (the paper's) or 4")
      ->check(CLI::IsMember({2, 4}))
      ->capture_default_str();
  c->add_flag("!--no-growth", o->settings.growth,
              "Two-pass: skip growth, the search again of missed pixels next to a hit");
  add_method_options(*c, o->method_options);
  c->add_option("--backend", o->backend, "Rendering backend (auto: gl when a context can be made)")
      ->check(CLI::IsMember({"cpu", "gl", "auto"}))
      ->capture_default_str();
  c->add_option("--gl-brick-size", o->backend_options.gl.max_brick_size,
                "GL: split the volume into bricks of at most N voxels a side (0: only beyond "
                "GL_MAX_3D_TEXTURE_SIZE); renders the same, for testing bricking");
  integer_in(c->add_option("--threads", o->backend_options.cpu.threads, "CPU threads (0: all)"), 0,
             1024)
      ->capture_default_str();
  c->add_option("--out", o->out, "Output image: PNG (.png) or JPEG (.jpg, .jpeg)")
      ->capture_default_str();
  c->add_option("--depth", o->depth, "Depth image (.pfm or .nrrd, float, misses +inf)");
  c->add_option("--stats", o->stats, "Statistics JSON");
  c->add_option("--classes", o->classes,
                "Two-pass pixel classes image, PNG or JPEG (the paper's Fig. 4)");
  c->add_option("--aux", o->aux, "Two-pass auxiliary image T, PNG or JPEG");
  c->add_flag("--compare-baseline", o->compare_baseline,
              "Also render the baseline and report the fidelity");
  c->add_flag("--compare-exact", o->compare_exact,
              "Also render the exact surface (the exact full traversal) and report this frame's "
              "wrong pixels against it (stats: fidelity.vs_exact)");
  c->add_option("--diff", o->diff, "Difference image against the baseline (Fig. 6 e-g)");
  c->add_flag("--distributed", o->distributed,
              "Run as one rank of an MPI job (mpirun -np P isocast render --distributed ...): "
              "each rank reads only its brick, draws its part of the rays on the cpu backend, "
              "and rank 0 writes the composited image");
  return [o] { return run(*o); };
}

}  // namespace isocast::cli
