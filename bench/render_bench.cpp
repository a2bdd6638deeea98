// CPU reference benchmark of the baseline: samples and time against the thread count. Prints a
// Markdown table, writes CSV; never a test. The models come from the suite's manifest
// (apps/isocast/bench/manifest.h); two-pass against n is `isocast bench` (docs/results.md).
//
//   render_bench [--manifest bench/manifests/full.json] [--models head,skull]
//                [--sizes 512,1024] [--threads 1,2] [--reps 3] [--csv FILE]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "isocast/io.h"
#include "isocast/render.h"
#include "manifest.h"

namespace {

using namespace isocast;

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::size_t p = 0;
  while (p < s.size()) {
    const std::size_t q = s.find(',', p);
    out.push_back(std::stoi(s.substr(p, q - p)));
    p = q == std::string::npos ? s.size() : q + 1;
  }
  return out;
}

// The fastest of `reps` renders (the samples are the same every time).
Frame best_of(Renderer& r, const Volume& v, const Camera& c, const RenderSettings& s, int reps) {
  Frame best = r.render(v, c, s);
  for (int i = 1; i < reps; ++i) {
    Frame f = r.render(v, c, s);
    if (f.stats.time_ms < best.stats.time_ms) best = std::move(f);
  }
  return best;
}

int run_baseline(const bench::Manifest& manifest, const std::string& which,
                 const std::vector<int>& sizes, const std::vector<int>& threads, int reps,
                 const std::string& csv_path) {
  auto renderer = make_cpu_renderer();
  std::ofstream csv(csv_path);
  csv << "model,size,threads,samples,samples_per_pixel,ms\n";
  std::printf("| model | size | threads | samples/pixel | ms/frame | speed-up vs 1 thread |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const bench::ModelSpec& m : manifest.models) {
    if (("," + which + ",").find("," + m.name + ",") == std::string::npos) continue;
    const Volume v = bench::load_model(m);
    for (int size : sizes) {
      double one_thread_ms = 0;
      for (int t : threads) {
        RenderSettings s;
        s.surfaces = m.surfaces;
        renderer->set_options({{t}, {}});
        const Camera cam =
            bench::camera_for(v, bench::views_of(manifest, m).front(), m, {size, size});
        const Frame f = best_of(*renderer, v, cam, s, reps);
        const double spp = double(f.stats.samples()) / (double(size) * size);
        if (t == threads.front()) one_thread_ms = f.stats.time_ms;
        std::printf("| %s | %d | %d | %.1f | %.0f | %.2fx |\n", m.name.c_str(), size, t, spp,
                    f.stats.time_ms, one_thread_ms / f.stats.time_ms);
        std::fflush(stdout);
        csv << m.name << "," << size << "," << t << "," << f.stats.samples() << "," << spp << ","
            << f.stats.time_ms << "\n";
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isocast CPU baseline benchmark: samples and time against threads"};
  std::string manifest = "bench/manifests/full.json", which = "head,skull", sizes = "512,1024",
              threads = "1,2", csv = "render_bench.csv";
  int reps = 3;
  app.add_option("--manifest", manifest, "The suite's manifest (its models)")
      ->capture_default_str();
  app.add_option("--models", which, "Models of the manifest, comma separated")
      ->capture_default_str();
  app.add_option("--sizes", sizes, "Image sizes, comma separated")->capture_default_str();
  app.add_option("--threads", threads, "Thread counts")->capture_default_str();
  app.add_option("--reps", reps, "Repetitions (the fastest is kept)")->capture_default_str();
  app.add_option("--csv", csv, "CSV output")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    return run_baseline(bench::load_manifest(manifest), which, parse_list(sizes),
                        parse_list(threads), reps, csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_bench: %s\n", e.what());
    return 2;
  }
}
