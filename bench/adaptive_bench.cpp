// The adaptive n over frame sequences: every sequence rendered with fixed
// n = 1..10 and with the controller, each frame against the baseline of the same frame.
// Prints a Markdown table per sequence and the targets, writes CSV.
//
//   adaptive_bench [--data DIR] [--backend cpu|gl] [--size 512] [--frames 24] [--csv FILE]
//                  [--frames-csv FILE]  (every frame of every config: to calibrate the controller)
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "isocast/adaptive.h"
#include "isocast/builtin.h"
#include "isocast/io.h"
#include "isocast/sequence.h"

namespace {

using namespace isocast;

struct Case {
  std::string model, file;  // file empty: the animated built-in
  SequenceKind kind;
  Surface surface;
  double sweep_from = 0, sweep_to = 0;
};

std::vector<Case> cases(const std::string& data) {
  const std::string ct = data + "/ct/cranium.nrrd", brain = data + "/mri/ch2better.nii.gz",
                    atlas = data + "/mri/aal.nii.gz";
  const Surface skin{-400, {0.91f, 0.77f, 0.66f, 1}}, bone{400, {0.95f, 0.94f, 0.9f, 1}},
      cortex{60, {0.93f, 0.8f, 0.75f, 1}}, labels{45.5, {0.7f, 0.85f, 0.95f, 1}};
  std::vector<Case> out;
  for (SequenceKind k : {SequenceKind::Orbit, SequenceKind::Zoom, SequenceKind::IsoSweep}) {
    out.push_back({"ct-skin", ct, k, skin, -600, -200});
    out.push_back({"ct-bone", ct, k, bone, 250, 700});
    out.push_back({"mri-brain", brain, k, cortex, 40, 100});
    out.push_back({"atlas-aal", atlas, k, labels, 20.5, 90.5});
  }
  out.push_back({"metaballs", "", SequenceKind::Animated, {0.5, {0.95f, 0.55f, 0.4f, 1}}});
  return out;
}

struct Totals {
  double time_ms = 0;
  std::uint64_t samples = 0, mism_total = 0, mism_worst = 0;
  double n_sum = 0, analysis_ms = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isocast adaptive-n benchmark over frame sequences"};
  std::string data = "data", backend = "cpu", csv_path = "adaptive_bench.csv", only, frames_path;
  int size = 512, frames = 24;
  app.add_option("--data", data, "Sample data folder")->capture_default_str();
  app.add_option("--backend", backend, "cpu or gl")->capture_default_str();
  app.add_option("--size", size, "Image size (square)")->capture_default_str();
  app.add_option("--frames", frames, "Frames per sequence")->capture_default_str();
  app.add_option("--csv", csv_path, "CSV output")->capture_default_str();
  app.add_option("--only", only, "Run only this model");
  app.add_option("--frames-csv", frames_path, "Per-frame CSV of every config (T analysis too)");
  CLI11_PARSE(app, argc, argv);

  std::unique_ptr<Renderer> renderer = make_renderer(backend);
  std::ofstream csv(csv_path);
  csv << "model,sequence,config,time_ms,samples,hit_miss_total,hit_miss_worst,mean_n,"
         "analysis_ms\n";
  std::ofstream frames_csv;
  if (!frames_path.empty()) {
    frames_csv.open(frames_path);
    frames_csv << "model,sequence,frame,config,n,next_n,time_ms,pass1_ms,pass2_ms,samples,"
                  "samples_pass1,samples_outline,samples_layer_change,samples_inner,hit_pixels,"
                  "rescued,texels,aux_hits,lone,tooth,s,hit_miss\n";
  }
  std::map<std::string, Volume> volumes;
  std::printf("# adaptive n, backend %s, %dx%d, %d frames a sequence\n\n", backend_name(renderer->backend()),
              size, size, frames);
  std::printf(
      "| model | sequence | auto ms | n=3 ms | best fixed (ms) | auto/best | samples auto/n=3 | "
      "hit/miss auto (worst) | n=3 (worst) | mean n | analysis %% | targets |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases(data)) {
    if (!only.empty() && c.model != only) continue;
    if (!c.file.empty() && !std::filesystem::exists(c.file)) {
      std::fprintf(stderr, "skipping %s: %s not found\n", c.model.c_str(), c.file.c_str());
      continue;
    }
    if (!c.file.empty() && !volumes.count(c.file)) volumes[c.file] = load_volume(c.file);
    SequenceSpec spec;
    spec.kind = c.kind;
    spec.frames = frames;
    spec.camera.width = spec.camera.height = size;
    spec.camera.elevation_deg = 15;
    spec.surfaces = {c.surface};
    spec.iso_from = c.sweep_from;
    spec.iso_to = c.sweep_to;
    if (c.file.empty())
      spec.animated_volume = [&](int i) {
        return make_builtin(c.model, 96, double(i) / frames).volume;
      };
    else
      spec.volume = &volumes[c.file];

    // Configs 1..10 fixed and 0 = auto, frame by frame so every config meets the same baseline.
    std::vector<int> configs{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    std::vector<Totals> totals(configs.size());
    std::vector<AdaptiveRenderer> adaptive;
    adaptive.emplace_back(*renderer);
    for (int i = 0; i < frames; ++i) {
      std::fprintf(stderr, "\r%s %s frame %d/%d ", c.model.c_str(), sequence_kind_name(c.kind),
                   i + 1, frames);
      const SequenceStep step = sequence_step(spec, i);
      const Volume v = c.file.empty() ? spec.animated_volume(i) : *spec.volume;
      const Camera cam = make_orbit_camera(v, step.camera);
      RenderSettings s;
      s.surfaces = step.surfaces;
      const Frame base = renderer->render(v, cam, s);
      // A different config renders first each frame: the first after the baseline meets a cold
      // cache (measured: +6% at 256²), which must not fall on one config.
      for (std::size_t r = 0; r < configs.size(); ++r) {
        const std::size_t k = (r + std::size_t(i)) % configs.size();
        Frame f;
        if (configs[k] == 0) {
          f = adaptive[0].render(v, cam, s);
        } else {
          RenderSettings t = s;
          t.method = Method::TwoPass;
          t.n = configs[k];
          t.analyze_aux = frames_csv.is_open();
          f = renderer->render(v, cam, t);
        }
        const std::uint64_t m = compare_frames(f, base, base.stats.step).hit_miss_mismatch;
        if (frames_csv.is_open()) {
          const FrameStats& fs = f.stats;
          const AuxAnalysis a = fs.analysis.value_or(AnalysisStats{}).aux;
          frames_csv << c.model << "," << sequence_kind_name(c.kind) << "," << i << ",";
          if (configs[k])
            frames_csv << "n" << configs[k];
          else
            frames_csv << "auto";
          frames_csv << "," << fs.n << "," << fs.next_n << "," << fs.time_ms << ","
                     << fs.pass1.time_ms << "," << fs.pass2.time_ms << "," << fs.samples() << ","
                     << fs.pass1.samples << "," << fs.classes[int(PixelClass::Outline)].samples << ","
                     << fs.classes[int(PixelClass::LayerChange)].samples << ","
                     << fs.classes[int(PixelClass::Inner)].samples << "," << fs.hit_pixels << ","
                     << fs.rescued_pixels << "," << a.texels << "," << a.hits << "," << a.lone
                     << "," << a.tooth << "," << a.s << "," << m << "\n";
        }
        Totals& tot = totals[k];
        tot.time_ms += f.stats.time_ms;
        tot.samples += f.stats.samples();
        tot.mism_total += m;
        tot.mism_worst = std::max(tot.mism_worst, m);
        tot.n_sum += f.stats.n;
        tot.analysis_ms += f.stats.analysis ? f.stats.analysis->wait_ms : 0;
      }
    }
    std::fprintf(stderr, "\n");
    std::size_t best = 1;
    for (std::size_t k = 1; k < configs.size(); ++k) {
      if (totals[k].time_ms < totals[best].time_ms) best = k;
      csv << c.model << "," << sequence_kind_name(c.kind) << ",n" << configs[k] << ","
          << totals[k].time_ms << "," << totals[k].samples << "," << totals[k].mism_total << ","
          << totals[k].mism_worst << "," << totals[k].n_sum / frames << ",0\n";
    }
    const Totals& a = totals[0];
    const Totals& n3 = totals[3];
    csv << c.model << "," << sequence_kind_name(c.kind) << ",auto," << a.time_ms << "," << a.samples
        << "," << a.mism_total << "," << a.mism_worst << "," << a.n_sum / frames << ","
        << a.analysis_ms << "\n";
    const bool fast = a.time_ms <= n3.time_ms,
               exact = a.mism_total <= n3.mism_total && a.mism_worst <= n3.mism_worst;
    const bool near_best = a.time_ms <= 1.15 * totals[best].time_ms;
    std::printf(
        "| %s | %s | %.0f | %.0f | n=%d (%.0f) | %.2f | %.2f | %llu (%llu) | %llu (%llu) | "
        "%.1f | %.2f | %s%s%s |\n",
        c.model.c_str(), sequence_kind_name(c.kind), a.time_ms, n3.time_ms, configs[best],
        totals[best].time_ms, a.time_ms / totals[best].time_ms,
        double(a.samples) / double(n3.samples), static_cast<unsigned long long>(a.mism_total),
        static_cast<unsigned long long>(a.mism_worst),
        static_cast<unsigned long long>(n3.mism_total),
        static_cast<unsigned long long>(n3.mism_worst), a.n_sum / frames,
        100 * a.analysis_ms / a.time_ms, fast ? "fast " : "SLOW ", exact ? "exact " : "LESS-EXACT ",
        near_best ? "near-best" : "FAR");
    std::fflush(stdout);
  }
  return 0;
}
