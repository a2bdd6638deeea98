// CPU reference benchmarks for the baseline (thread scaling) and the two-pass method
// (acceleration and fidelity against n). Prints Markdown tables, writes CSV; never a test.
//
//   render_bench baseline [--data DIR] [--sizes 512,1024] [--threads 1,2] [--reps 3]
//   render_bench twopass  [--data DIR] [--sizes 512,1024] [--n-max 10] [--reps 1]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "isocast/fidelity.h"
#include "isocast/io.h"
#include "isocast/render.h"

namespace {

using namespace isocast;

struct Model {
  std::string name, file;
  std::vector<Surface> surfaces;
};

Surface surface(double v, float r, float g, float b, float a = 1) { return {v, {r, g, b, a}}; }

// Stand-ins for the paper's models, from the packaged scans (docs/datasets.md).
std::vector<Model> models(const std::string& data) {
  const Surface skin = surface(-400, 0.91f, 0.77f, 0.66f), bone = surface(400, 0.95f, 0.94f, 0.9f);
  Surface glass_skin = skin;
  glass_skin.color.a = 0.3f;
  return {{"ct-skin", data + "/ct/cranium.nrrd", {skin}},
          {"ct-bone", data + "/ct/cranium.nrrd", {bone}},
          {"ct-transparent", data + "/ct/cranium.nrrd", {glass_skin, bone}},
          {"mri-brain", data + "/mri/ch2better.nii.gz", {surface(60, 0.93f, 0.8f, 0.75f)}},
          {"atlas-aal", data + "/mri/aal.nii.gz", {surface(45.5, 0.7f, 0.85f, 0.95f)}}};
}

struct View {
  std::string name;
  double azimuth, elevation;
};
const std::vector<View> kViews{{"anterior", 0, 0}, {"left", 90, 0}, {"oblique", 35, 20}};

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

Camera camera_for(const Volume& v, int size, const View& view) {
  CameraParams p;
  p.width = p.height = size;
  p.azimuth_deg = view.azimuth;
  p.elevation_deg = view.elevation;
  return make_orbit_camera(v, p);
}

int run_baseline(const std::string& data, const std::vector<int>& sizes,
                 const std::vector<int>& threads, int reps, const std::string& csv_path) {
  auto renderer = make_cpu_renderer();
  std::ofstream csv(csv_path);
  csv << "model,size,threads,samples,samples_per_pixel,ms\n";
  std::printf("| model | size | threads | samples/pixel | ms/frame | speed-up vs 1 thread |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const Model& m : models(data)) {
    if (m.name != "ct-skin" && m.name != "ct-bone") continue;
    const Volume v = load_volume(m.file);
    for (int size : sizes) {
      double one_thread_ms = 0;
      for (int t : threads) {
        RenderSettings s;
        s.surfaces = m.surfaces;
        s.threads = t;
        const Frame f = best_of(*renderer, v, camera_for(v, size, kViews[0]), s, reps);
        const double spp = double(f.stats.samples) / (double(size) * size);
        if (t == threads.front()) one_thread_ms = f.stats.time_ms;
        std::printf("| %s | %d | %d | %.1f | %.0f | %.2fx |\n", m.name.c_str(), size, t, spp,
                    f.stats.time_ms, one_thread_ms / f.stats.time_ms);
        std::fflush(stdout);
        csv << m.name << "," << size << "," << t << "," << f.stats.samples << "," << spp << ","
            << f.stats.time_ms << "\n";
      }
    }
  }
  return 0;
}

int run_twopass(const std::string& data, const std::vector<int>& sizes, int n_max, int reps,
                const std::string& csv_path) {
  auto renderer = make_cpu_renderer();
  std::ofstream csv(csv_path);
  csv << "model,size,view,n,baseline_samples,samples,samples_pass1,samples_pass2,baseline_ms,ms,"
         "pass1_ms,pass2_ms,speedup_samples,speedup_time,hit_miss,hit_miss_share,layer_mismatch,"
         "max_depth_steps,psnr_db,share_over_2,outline_pixels,culled_pixels,baseline_shading,"
         "shading,speedup_fetches\n";
  std::printf("| model | size | view | n | speed-up samples | speed-up time | hit/miss | "
              "hit/miss %% | layer | max depth (steps) | PSNR dB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::string loaded;
  Volume v;
  for (const Model& m : models(data)) {
    if (!std::filesystem::exists(m.file)) {
      std::fprintf(stderr, "skipping %s: %s not found (run scripts/fetch_data.sh)\n",
                   m.name.c_str(), m.file.c_str());
      continue;
    }
    if (loaded != m.file) v = load_volume(m.file), loaded = m.file;
    for (int size : sizes)
      for (const View& view : kViews) {
        const Camera cam = camera_for(v, size, view);
        RenderSettings s;
        s.surfaces = m.surfaces;
        const Frame base = best_of(*renderer, v, cam, s, reps);
        s.method = Method::TwoPass;
        for (int n = 1; n <= n_max; ++n) {
          s.n = n;
          const Frame f = best_of(*renderer, v, cam, s, reps);
          const Fidelity fid = compare_frames(f, base, base.stats.step);
          const double sp_s = double(base.stats.samples) / double(f.stats.samples);
          const double sp_t = base.stats.time_ms / f.stats.time_ms;
          std::printf("| %s | %d | %s | %d | %.2f | %.2f | %llu | %.4f | %llu | %.2f | %.1f |\n",
                      m.name.c_str(), size, view.name.c_str(), n, sp_s, sp_t,
                      static_cast<unsigned long long>(fid.hit_miss_mismatch),
                      100 * fid.hit_miss_share(),
                      static_cast<unsigned long long>(fid.layer_mismatch),
                      fid.max_depth_error_steps, std::isinf(fid.psnr_db) ? 999.0 : fid.psnr_db);
          std::fflush(stdout);
          const FrameStats& st = f.stats;
          csv << m.name << "," << size << "," << view.name << "," << n << ","
              << base.stats.samples << "," << st.samples << "," << st.samples_pass1 << ","
              << st.samples_pass2 << "," << base.stats.time_ms << "," << st.time_ms << ","
              << st.time_pass1_ms << "," << st.time_pass2_ms << "," << sp_s << "," << sp_t << ","
              << fid.hit_miss_mismatch << "," << fid.hit_miss_share() << ","
              << fid.layer_mismatch << "," << fid.max_depth_error_steps << ","
              << (std::isinf(fid.psnr_db) ? 999.0 : fid.psnr_db) << "," << fid.share_over_2
              << "," << st.class_pixels[int(PixelClass::Outline)] << ","
              << st.class_pixels[int(PixelClass::Culled)] << "," << base.stats.samples_shading
              << "," << st.samples_shading << ","
              << double(base.stats.samples + base.stats.samples_shading) /
                     double(st.samples + st.samples_shading)
              << "\n";
        }
      }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isocast CPU render benchmarks"};
  app.require_subcommand(1);
  std::string data = "data", sizes = "512,1024", threads = "1,2", csv = "render_bench.csv";
  int reps = 3, n_max = 10;
  for (auto* sub : {app.add_subcommand("baseline", "Baseline samples and ms, thread scaling"),
                    app.add_subcommand("twopass", "Two-pass acceleration and fidelity, n=1..N")}) {
    sub->add_option("--data", data, "Sample data folder")->capture_default_str();
    sub->add_option("--sizes", sizes, "Image sizes, comma separated")->capture_default_str();
    sub->add_option("--reps", reps, "Repetitions (the fastest is kept)")->capture_default_str();
    sub->add_option("--csv", csv, "CSV output")->capture_default_str();
  }
  app.get_subcommand("baseline")->add_option("--threads", threads, "Thread counts")
      ->capture_default_str();
  app.get_subcommand("twopass")->add_option("--n-max", n_max, "Largest n")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    if (app.got_subcommand("baseline"))
      return run_baseline(data, parse_list(sizes), parse_list(threads), reps, csv);
    return run_twopass(data, parse_list(sizes), n_max, reps, csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_bench: %s\n", e.what());
    return 2;
  }
}
