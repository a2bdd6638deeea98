#include "runner.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include "../volume_source.h"
#include "isocast/adaptive.h"
#include "isocast/error.h"
#include "isocast/fidelity.h"
#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"
#endif
#include "isocast/io.h"
#include "machine.h"
#include "peer.h"
#include "progress.h"
#include "resample.h"
#include "sheet.h"

namespace isocast::bench {
namespace {

bool wanted(const RunOptions& o, const ModelSpec& m) {
  return o.only.empty() || std::find(o.only.begin(), o.only.end(), m.name) != o.only.end();
}

std::vector<std::string> backends_of(const Manifest& m, const RunOptions& o) {
  return o.backend ? std::vector<std::string>{*o.backend} : m.backends;
}

bool peers_on(const Manifest& m, const RunOptions& o) {
  return o.peers.value_or(m.peers.enabled);
}

bool peer_size(const Manifest& m, const ImageSize& s) {
  return m.peers.sizes.empty() ||
         std::find(m.peers.sizes.begin(), m.peers.sizes.end(), s) != m.peers.sizes.end();
}

// Relative cost of one configuration, for the ETA: pixels times renders, two-pass at n >= 2
// counted at a quarter of a full march (the measured speed-ups are 3-10x).
double cost(const ImageSize& s, int renders, bool full_march) {
  return double(s.width) * s.height * renders * (full_march ? 1.0 : 0.25);
}

struct Measured {
  Frame frame;  // the counting render
  Timing time;  // the frames alone: a pyramid built on the way is in build_ms
  double build_ms = 0;
};

// Switches the GL backend's sample counters (GlOptions::count_samples) on or off.
void count_samples(Renderer& r, RendererOptions& options, bool on) {
  options.gl.count_samples = on;
  r.set_options(options);
}

// The first render counts samples (GlOptions::count_samples) and warms up; `warmup - 1` more
// are untimed; `reps` timed renders of the fast path follow. With warmup 0 the counting render
// is the first timed one. GL drivers that compile on first dispatch do it on a 16x16 frame of
// both variants first.
Measured measure(Renderer& r, RendererOptions& options, const Volume& v, const Camera& c,
                 const RenderSettings& s, int warmup, int reps) {
  Measured m;
  if (r.backend() == Backend::Gl) {
    Camera tiny = c;
    tiny.width = tiny.height = 16;
    for (bool stats : {false, true}) {
      count_samples(r, options, stats);
      m.build_ms += r.render(v, tiny, s).stats.skip_build_ms;
    }
  }
  count_samples(r, options, true);
  m.frame = r.render(v, c, s);
  m.build_ms += m.frame.stats.skip_build_ms;
  // A frame's time without the pyramid's build: the build is once per volume, not per frame.
  auto frame_ms = [](const FrameStats& st) { return st.time_ms - st.skip_build_ms; };
  std::vector<double> ms;
  if (warmup == 0) ms.push_back(frame_ms(m.frame.stats));
  count_samples(r, options, false);
  for (int i = 1; i < warmup; ++i) r.render(v, c, s);
  while (int(ms.size()) < reps) ms.push_back(frame_ms(r.render(v, c, s).stats));
  m.time = make_timing(ms);
  count_samples(r, options, true);
  return m;
}

// The adaptive controller settled on the view (AdaptiveRenderer::settle), then measured as
// the configurations are at what it settled on: the method and n of its last frame, the
// skipping baseline or two-pass at n with T's analysis. Certified, settle stops at its first
// frame (every n draws the image `--n auto` gives), two-pass at n_start_certified; where the
// controller takes another n or the baseline from it, the view's next frame is rendered too
// (its n in the history), and that is what is measured: the frames of a still view after the
// first.
struct Settled {
  Measured m;
  RenderSettings settings;
  std::vector<int> history;  // the n of each settling frame, 0 for a baseline frame
};
Settled measure_auto(Renderer& r, RendererOptions& options, const Volume& v, const Camera& c,
                     RenderSettings s, int frames, int warmup, int reps) {
  AdaptiveRenderer adaptive(r);
  Settled a;
  Frame last = adaptive.settle(v, c, s, frames, &a.history);
  if (last.stats.next_method != last.stats.method ||
      (last.stats.method == Method::TwoPass && last.stats.next_n != last.stats.n)) {
    last = adaptive.render(v, c, s);
    a.history.push_back(last.stats.method == Method::Baseline ? 0 : last.stats.n);
  }
  s.method = last.stats.method;
  s.n = last.stats.n;
  s.analyze_aux = s.method == Method::TwoPass;
  a.settings = s;
  a.m = measure(r, options, v, c, s, warmup, reps);
  return a;
}

Row make_row(const ModelSpec& model, const std::string& backend, const ViewSpec& view,
             const std::string& method, const Measured& m, const Measured& base,
             const Measured* skipping = nullptr) {
  Row row;
  row.model = model.name;
  row.paper = model.paper;
  row.backend = backend;
  row.renderer = renderer_description(m.frame.stats);
  row.view = view.name;
  row.width = m.frame.stats.width;
  row.height = m.frame.stats.height;
  row.method = method;
  row.n = m.frame.stats.method == Method::Baseline ? 0 : m.frame.stats.n;
  row.time = m.time;
  row.stats = m.frame.stats;
  row.covered_pixels = base.frame.stats.hit_pixels;
  row.limit_reads = double(row.covered_pixels) * 32;
  row.efficiency = row.limit_reads > 0 ? double(row.stats.voxel_reads()) / row.limit_reads : 0;
  row.accel_time = row.time.min_ms > 0 ? base.time.min_ms / row.time.min_ms : 0;
  row.accel_time_median = row.time.median_ms > 0 ? base.time.median_ms / row.time.median_ms : 0;
  row.accel_reads = row.stats.voxel_reads() ? double(base.frame.stats.voxel_reads()) /
                                                double(row.stats.voxel_reads())
                                          : 0;
  if (skipping) {
    row.skip_accel_time = row.time.min_ms > 0 ? skipping->time.min_ms / row.time.min_ms : 0;
    row.skip_accel_reads = row.stats.voxel_reads() ? double(skipping->frame.stats.voxel_reads()) /
                                                       double(row.stats.voxel_reads())
                                                 : 0;
  }
  row.fidelity = compare_frames(m.frame, base.frame, base.frame.stats.step);
  return row;
}

// The steps of a run, in order; run_suite walks the same list.
struct Step {
  enum Kind { Config, Sheet, ImageScaling, VolumeScaling, Peer } kind;
  const ModelSpec* model = nullptr;
  std::string backend;
  ImageSize size;
  const ViewSpec* view = nullptr;
  int volume_n = 0;
  double work = 0;
};

// A GL backend on a GPU (not a software rasteriser): the scaling study adds its GPU sizes.
bool on_gpu(const std::string& backend) {
#ifdef ISOCAST_HAS_GL
  std::string info;
  return backend != "cpu" && gl_available(&info) && info.find("llvmpipe") == std::string::npos &&
         info.find("softpipe") == std::string::npos;
#else
  (void)backend;
  return false;
#endif
}

std::vector<Step> steps_of(const Manifest& m, const RunOptions& o) {
  std::vector<Step> steps;
  const int per = std::max(m.warmup, 1) + m.reps - (m.warmup == 0 ? 1 : 0);
  const std::vector<std::string> backends = backends_of(m, o);
  for (const ModelSpec& model : m.models) {
    if (!wanted(o, model)) continue;
    for (const std::string& b : backends)
      for (const ImageSize& size : m.sizes)
        for (const ViewSpec& view : views_of(m, model)) {
          // The baselines, each n, auto and the paper's: one step for the lot, as they share
          // the baseline.
          double w = 3 * cost(size, per, true);
          for (int n : m.n) w += cost(size, per, n == 1);
          if (m.n_auto) w += 3 * cost(size, per + m.auto_frames / 2, false);
          steps.push_back({Step::Config, &model, b, size, &view, 0, w});
          if (b == backends.front() && &view == &views_of(m, model).front() && peers_on(m, o) &&
              peer_size(m, size))
            steps.push_back({Step::Peer, &model, b, size, &view, 0,
                             cost(size, int(m.peers.modes.size()) * m.peers.frames, true) +
                                 2 * cost(size, m.auto_frames + 2 * m.peers.frames, false)});
        }
    if (!m.sheet_n.empty())
      steps.push_back(
          {Step::Sheet, &model, backends.front(), m.sheet_size, &views_of(m, model).front(), 0,
           cost(m.sheet_size, 1, true) + cost(m.sheet_size, int(m.sheet_n.size()), false)});
  }
  if (m.scaling && o.scaling) {
    const ScalingSpec& sc = *m.scaling;
    const ModelSpec* model = nullptr;
    for (const ModelSpec& x : m.models)
      if (x.name == sc.model) model = &x;
    const int per_s = std::max(m.warmup, 1) + sc.reps;
    std::vector<ImageSize> sizes = sc.image_sizes;
    if (on_gpu(backends.front()))
      sizes.insert(sizes.end(), sc.gpu_image_sizes.begin(), sc.gpu_image_sizes.end());
    for (const ImageSize& size : sizes)
      steps.push_back({Step::ImageScaling, model, backends.front(), size,
                       &views_of(m, *model).front(), 0,
                       cost(size, per_s, true) + cost(size, per_s, false)});
    for (int n : sc.volume_sizes)
      steps.push_back({Step::VolumeScaling, model, backends.front(), sc.volume_image_size,
                       &views_of(m, *model).front(), n,
                       cost(sc.volume_image_size, per_s, true) * n / 256.0});
  }
  return steps;
}

// Our side of a peer: VTK's ray cast on the GL backend, on the same GL driver, where this
// build and machine have GL; flying edges against the CPU, our default.
std::string peer_backend(const std::string& mode) {
#ifdef ISOCAST_HAS_GL
  if (mode == "raycast" && gl_available()) return "gl";
#else
  (void)mode;
#endif
  return "cpu";
}

// Our default (auto, certified) beside a peer: settled on the view, then its frame at the
// fixed isovalue(s) and with a new isovalue every frame (V + iso_step and V in turn, as the
// peer is timed), at the method and n it settled on; as many frames as the peer's.
struct OursAtPeer {
  std::string method;  // "baseline" or "twopass n=K"
  double ms = 0, new_iso_ms = 0;
};
OursAtPeer ours_at_peer(Renderer& r, RendererOptions& options, const Volume& v, const Camera& c,
                        RenderSettings s, const Manifest& m, double iso_step) {
  s.method = Method::TwoPass;
  const Settled a =
      measure_auto(r, options, v, c, s, m.auto_frames, m.peers.warmup, m.peers.frames);
  OursAtPeer o;
  o.method = a.settings.method == Method::Baseline ? std::string("baseline")
                                                   : "twopass n=" + std::to_string(a.settings.n);
  o.ms = a.m.time.min_ms;
  RenderSettings moved = a.settings;
  count_samples(r, options, false);
  std::vector<double> ms;
  for (int f = 0; f < std::max(m.peers.frames, 2); ++f) {
    for (std::size_t i = 0; i < moved.surfaces.size(); ++i)
      moved.surfaces[i].value = a.settings.surfaces[i].value + (f % 2 == 0 ? iso_step : 0);
    const FrameStats st = r.render(v, c, moved).stats;
    ms.push_back(st.time_ms - st.skip_build_ms);
  }
  count_samples(r, options, true);
  o.new_iso_ms = make_timing(ms).min_ms;
  return o;
}

void check_files(const Manifest& m, const RunOptions& o, std::vector<std::string>& skipped,
                 std::vector<const ModelSpec*>& missing) {
  for (const ModelSpec& model : m.models) {
    if (!wanted(o, model) || cli::builtin_name(model.file) || std::filesystem::exists(model.file))
      continue;
    if (!model.optional)
      throw InputError(m.path + ": model '" + model.name + "': " + model.file +
                       " not found (scripts/fetch_data.sh fetches the sample scans; mark a "
                       "model \"optional\": true to skip it when its file is missing)");
    skipped.push_back(model.name + ": " + model.file + " not found");
    missing.push_back(&model);
  }
  for (const std::string& name : o.only)
    if (std::none_of(m.models.begin(), m.models.end(),
                     [&](const ModelSpec& x) { return x.name == name; }))
      throw InputError("--only " + name + ": " + m.path + " has no such model");
}

}  // namespace

std::string slug(const std::string& name) {
  std::string s;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      s += char(std::tolower(static_cast<unsigned char>(c)));
    else if (!s.empty() && s.back() != '-')
      s += '-';
  }
  while (!s.empty() && s.back() == '-') s.pop_back();
  return s.empty() ? "model" : s;
}

Plan plan_suite(const Manifest& m, const RunOptions& o) {
  Plan p;
  std::vector<const ModelSpec*> missing;
  std::vector<std::string> skipped;
  check_files(m, o, skipped, missing);
  for (const std::string& s : skipped) p.lines.push_back("skipped: " + s);
  const int per = std::max(m.warmup, 1) + m.reps - (m.warmup == 0 ? 1 : 0);
  for (const Step& s : steps_of(m, o)) {
    ++p.steps;
    if (s.kind == Step::Config)
      // The baselines (plain, skipping, sampled), each n, and auto exact, sampled and paper's.
      p.renders += per * (3 + int(m.n.size())) + (m.n_auto ? 3 * (m.auto_frames + m.reps) : 0);
  }
  const std::vector<std::string> backends = backends_of(m, o);
  for (const ModelSpec& model : m.models) {
    if (!wanted(o, model)) continue;
    std::string line = model.name + " (" + model.paper + "): " + model.file + ", " +
                       std::to_string(model.surfaces.size()) + " surface(s), views";
    for (const ViewSpec& v : views_of(m, model)) line += " " + v.name;
    p.lines.push_back(line);
  }
  std::string cfg = "backends";
  for (const auto& b : backends) cfg += " " + b;
  cfg += "; sizes";
  for (const auto& s : m.sizes) cfg += " " + s.text();
  cfg += "; n";
  for (int n : m.n) cfg += " " + std::to_string(n);
  if (m.n_auto) cfg += " auto";
  cfg += "; reps " + std::to_string(m.reps) + ", warm-up " + std::to_string(m.warmup);
  p.lines.push_back(cfg);
  if (m.scaling && o.scaling) p.lines.push_back("scaling: " + m.scaling->model);
  p.lines.push_back(std::string("peers: ") + (peers_on(m, o) ? "on" : "off"));
  return p;
}

Results run_suite(const Manifest& m, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Results res;
  res.manifest = m.path;
  res.manifest_name = m.name;
  res.command = o.command;
  res.date = utc_now();
  res.machine = describe_machine();
  res.sheet_n = m.sheet_n;
  std::vector<const ModelSpec*> missing;
  check_files(m, o, res.skipped, missing);
  for (const std::string& s : res.skipped) std::fprintf(stderr, "bench: skipping %s\n", s.c_str());
  auto is_missing = [&](const ModelSpec* x) {
    return std::find(missing.begin(), missing.end(), x) != missing.end();
  };

  std::vector<Step> steps = steps_of(m, o);
  double total = 0;
  for (const Step& s : steps) total += s.work;
  Progress progress(int(steps.size()), total, stderr_is_tty());
  std::filesystem::create_directories(o.out_dir);

  RendererOptions options;
  options.cpu.threads = o.threads.value_or(m.threads);
  std::map<std::string, std::unique_ptr<Renderer>> renderers;
  auto renderer = [&](const std::string& name) -> Renderer& {
    auto& r = renderers[name];
    if (!r) r = cli::open_renderer(name, options);
    return *r;
  };
  const ModelSpec* loaded_model = nullptr;
  Volume volume;
  auto volume_of = [&](const ModelSpec& model) -> const Volume& {
    const bool same = loaded_model && loaded_model->file == model.file &&
                      loaded_model->builtin_size == model.builtin_size;
    if (!same) {
      volume = Volume();  // free the last one first
      volume = load_model(model);
    }
    loaded_model = &model;
    return volume;
  };
  auto settings_of = [&](const ModelSpec& model) {
    RenderSettings s;
    s.surfaces = model.surfaces;
    s.refine_iterations = m.refine_iterations;
    return s;
  };
  std::string peer_unavailable;                 // set once the peer said it cannot run here
  std::map<std::string, std::string> peer_raw;  // model -> raw file written for the peer

  for (const Step& step : steps) {
    const ModelSpec& model = *step.model;
    std::string what = model.name + " " + step.size.text();
    if (step.view) what += " " + step.view->name;
    if (is_missing(&model)) {
      progress.advance(step.work, what + " (skipped)");
      continue;
    }
    progress.note(what);
    const Volume& v = volume_of(model);
    Renderer& r = renderer(step.backend);
    RenderSettings s = settings_of(model);

    if (step.kind == Step::Config) {
      const Camera cam = camera_for(v, *step.view, model, step.size);
      // The plain baseline (every sample) is the reference of every figure; the skipping one
      // is the exact method to beat.
      RenderSettings plain = s;
      plain.method = Method::Baseline;
      plain.skip = SkipMode::None;
      const Measured base = measure(r, options, v, cam, plain, m.warmup, m.reps);
      const std::string desc = step.backend + ": " + renderer_description(base.frame.stats);
      if (std::find(res.renderers.begin(), res.renderers.end(), desc) == res.renderers.end())
        res.renderers.push_back(desc);
      res.rows.push_back(make_row(model, step.backend, *step.view, "baseline", base, base));
      RenderSettings skipping_settings = s;
      skipping_settings.method = Method::Baseline;
      progress.note(what + " skipping baseline");
      const Measured skipping = measure(r, options, v, cam, skipping_settings, m.warmup, m.reps);
      res.rows.push_back(
          make_row(model, step.backend, *step.view, "skipping", skipping, base, &skipping));
      RenderSettings t = s;  // the defaults: certified two-pass with skipping
      t.method = Method::TwoPass;
      for (int n : m.n) {
        progress.note(what + " n=" + std::to_string(n));
        t.n = n;
        res.rows.push_back(make_row(model, step.backend, *step.view, "twopass",
                                    measure(r, options, v, cam, t, m.warmup, m.reps), base,
                                    &skipping));
      }
      auto auto_row = [&](const RenderSettings& a_settings, const std::string& label) {
        progress.note(what + " " + label);
        const Settled a =
            measure_auto(r, options, v, cam, a_settings, m.auto_frames, m.warmup, m.reps);
        Row row = make_row(model, step.backend, *step.view, label, a.m, base, &skipping);
        row.auto_history = a.history;
        row.chosen = method_name(a.settings.method);
        res.rows.push_back(std::move(row));
      };
      // The sampled intersection beside the exact one: the paper's reference (the plain ray
      // caster sampling every half voxel), whose wrong pixels against the exact image are what
      // sampling steps over, and certified auto sampled.
      RenderSettings sampled_plain = plain;
      sampled_plain.intersect = Intersect::Sampled;
      progress.note(what + " sampled baseline");
      res.rows.push_back(make_row(model, step.backend, *step.view, "sampled baseline",
                                  measure(r, options, v, cam, sampled_plain, m.warmup, m.reps),
                                  base, &skipping));
      if (m.n_auto) {
        auto_row(t, "auto");
        RenderSettings sampled = t;
        sampled.intersect = Intersect::Sampled;
        auto_row(sampled, "sampled auto");
        RenderSettings paper = sampled;
        paper.skip = SkipMode::None;
        paper.certify = false;
        auto_row(paper, "paper");
      }
    } else if (step.kind == Step::Peer) {
      const Camera cam = camera_for(v, *step.view, model, step.size);
      RenderSettings plain = s;
      plain.method = Method::Baseline;
      plain.skip = SkipMode::None;
      const Frame exact = r.render(v, cam, plain);  // the image both peers are held against
      const double iso_step = new_iso_step(v);
      std::map<std::string, OursAtPeer> ours;  // backend -> our default there
      for (const std::string& mode : m.peers.modes) {
        PeerRow pr;
        if (peer_unavailable.empty()) {
          std::filesystem::create_directories(o.out_dir + "/peers");
          PeerJob job;
          job.python = o.python;
          job.script = o.peer_script;
          job.mode = mode;
          job.frames = m.peers.frames;
          job.warmup = m.peers.warmup;
          job.iso_step = iso_step;
          job.raw_path = o.out_dir + "/peers/" + slug(model.name) + ".raw";
          if (!peer_raw.count(model.name)) peer_raw[model.name] = write_peer_raw(v, job.raw_path);
          job.raw_type = peer_raw[model.name];
          job.work_prefix =
              o.out_dir + "/peers/" + slug(model.name) + "_" + step.size.text() + "_" + mode;
          progress.note(what + " VTK " + mode);
          pr = run_peer(job, v, cam, model.surfaces, exact);
          if (pr.unavailable) {
            peer_unavailable = pr.reason;
            std::fprintf(stderr, "\nbench: VTK peers skipped: %s\n", pr.reason.c_str());
          } else if (!pr.available) {
            std::fprintf(stderr, "\nbench: VTK %s failed on %s: %s\n", mode.c_str(),
                         model.name.c_str(), pr.reason.c_str());
          }
        } else {
          pr.mode = mode;
          pr.width = step.size.width;
          pr.height = step.size.height;
          pr.reason = peer_unavailable;
          pr.unavailable = true;
        }
        pr.model = model.name;
        pr.view = step.view->name;
        pr.ours_backend = peer_backend(mode);
        if (!pr.unavailable) {  // ours only beside a peer that ran, or may run another time
          if (!ours.count(pr.ours_backend)) {
            progress.note(what + " ours on " + pr.ours_backend + " for the peers");
            ours[pr.ours_backend] =
                ours_at_peer(renderer(pr.ours_backend), options, v, cam, s, m, iso_step);
          }
          const OursAtPeer& us = ours.at(pr.ours_backend);
          pr.ours_method = us.method;
          pr.ours_ms = us.ms;
          pr.ours_new_iso_ms = us.new_iso_ms;
        }
        res.peers.push_back(pr);
      }
    } else if (step.kind == Step::Sheet) {
      const Camera cam = camera_for(v, *step.view, model, step.size);
      const std::string path = o.out_dir + "/sheets/" + slug(model.name) + ".png";
      std::filesystem::create_directories(o.out_dir + "/sheets");
      write_png(path, image_sheet(r, v, cam, s, m.sheet_n));
      res.sheets.push_back(path);
    } else {  // scaling
      const ScalingSpec& sc = *m.scaling;
      Volume resampled;
      if (step.kind == Step::VolumeScaling) resampled = resample_cube(v, step.volume_n, options.cpu.threads);
      const Volume& sv = step.kind == Step::VolumeScaling ? resampled : v;
      const Camera cam = camera_for(sv, *step.view, model, step.size);
      RenderSettings plain = s;
      plain.method = Method::Baseline;
      plain.skip = SkipMode::None;
      const Measured base = measure(r, options, sv, cam, plain, m.warmup, sc.reps);
      RenderSettings t = s;
      t.method = Method::TwoPass;
      t.n = sc.n;
      const Measured two = measure(r, options, sv, cam, t, m.warmup, sc.reps);
      ScalingRow row;
      row.axis = step.kind == Step::VolumeScaling ? "volume" : "image";
      row.model = model.name;
      row.backend = step.backend;
      row.width = step.size.width;
      row.height = step.size.height;
      for (int a = 0; a < 3; ++a) row.dims[a] = sv.dims()[a];
      row.n = sc.n;
      row.covered_pixels = base.frame.stats.hit_pixels;
      row.baseline_ms = base.time.min_ms;
      row.twopass_ms = two.time.min_ms;
      row.pyramid_ms = two.build_ms;
      row.baseline_reads = base.frame.stats.voxel_reads();
      row.twopass_reads = two.frame.stats.voxel_reads();
      const bool exact = two.frame.stats.intersect == Intersect::Exact;
      row.pass1_reads = exact ? two.frame.stats.pass1.reads : 8 * two.frame.stats.pass1.samples;
      row.pass2_reads = exact ? two.frame.stats.pass2.reads : 8 * two.frame.stats.pass2.samples;
      row.hit_miss = compare_frames(two.frame, base.frame, base.frame.stats.step).hit_miss_mismatch;
      res.scaling.push_back(row);
    }
    progress.advance(step.work, what);
  }
  for (const auto& [name, raw] : peer_raw)
    std::filesystem::remove(o.out_dir + "/peers/" + slug(name) + ".raw");
  progress.finish();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace isocast::bench
