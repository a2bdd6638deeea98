// GL backend benchmark (issue 4): the baseline against the two-pass method for n = 1..N on the
// CT head (skin -400, bone 400) and the MRI brain, on the GL backend, in one run. Prints a
// Markdown table (ms per frame, speed-up in time and in samples, fidelity) and writes CSV.
//
//   gl_bench [--data DIR] [--size 1024x1024] [--n-max 10] [--warmup 1] [--reps 3] [--csv F]
//            [--models ct-skin,ct-bone,mri-brain] [--hw-filter]
//
// Per configuration: a 16x16 render of each variant (drivers that compile on first dispatch),
// one full render of the stats variant (its samples; it also warms up), `warmup - 1` more
// untimed renders and `reps` timed ones of the fast path (no counters); the fastest is
// reported. With --reps 0 the stats render's own time is reported.
// Time is FrameStats::time_ms: GPU timer queries per pass plus the readback (on llvmpipe the
// host clock around glFinish, as its timer queries read ~0).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "isocast/error.h"
#include "isocast/fidelity.h"
#include "isocast/gl.h"
#include "isocast/io.h"
#include "isocast/render.h"

namespace {

using namespace isocast;

struct Model {
  std::string name, file;
  std::vector<Surface> surfaces;
};

Surface surface(double v, float r, float g, float b) {
  return {v, {r, g, b, 1}};
}

// As bench/render_bench.cpp. The brain's 60: the lower edge of the tissue peak of the
// ch2better histogram (`isocast info`: background below 4, tissue 50..130).
std::vector<Model> models(const std::string& data) {
  return {{"ct-skin", data + "/ct/cranium.nrrd", {surface(-400, 0.91f, 0.77f, 0.66f)}},
          {"ct-bone", data + "/ct/cranium.nrrd", {surface(400, 0.95f, 0.94f, 0.9f)}},
          {"mri-brain", data + "/mri/ch2better.nii.gz", {surface(60, 0.93f, 0.8f, 0.75f)}}};
}

struct Timed {
  Frame frame;      // the stats render (samples, classes, images)
  double ms = 0;    // fastest FrameStats::time_ms of the timed renders
  double wall = 0;  // fastest host wall time of render() (upload excluded: warm)
  double p1 = 0, p2 = 0;
};

// The fastest of the timed renders, as bench/render_bench.cpp: on a shared machine the noise
// only ever adds time.
double fastest(const std::vector<double>& v) {
  return v.empty() ? 0 : *std::min_element(v.begin(), v.end());
}

Timed measure(Renderer& r, const Volume& v, const Camera& c, RenderSettings s, int warmup,
              int reps) {
  using clock = std::chrono::steady_clock;
  Timed t;
  // Drivers that compile a program on its first dispatch (llvmpipe) do it here, on a 16x16
  // frame, for both variants.
  Camera tiny = c;
  tiny.width = tiny.height = 16;
  s.collect_stats = false;
  r.render(v, tiny, s);
  s.collect_stats = true;
  r.render(v, tiny, s);
  auto w0 = clock::now();
  t.frame = r.render(v, c, s);
  const double stats_wall = std::chrono::duration<double, std::milli>(clock::now() - w0).count();
  s.collect_stats = false;
  for (int i = 1; i < warmup; ++i) r.render(v, c, s);
  std::vector<double> ms, wall, p1, p2;
  for (int i = 0; i < reps; ++i) {
    w0 = clock::now();
    const Frame f = r.render(v, c, s);
    wall.push_back(std::chrono::duration<double, std::milli>(clock::now() - w0).count());
    ms.push_back(f.stats.time_ms);
    p1.push_back(f.stats.time_pass1_ms);
    p2.push_back(f.stats.time_pass2_ms);
  }
  if (reps == 0) {
    ms = {t.frame.stats.time_ms};
    wall = {stats_wall};
    p1 = {t.frame.stats.time_pass1_ms};
    p2 = {t.frame.stats.time_pass2_ms};
  }
  t.ms = fastest(ms);
  t.wall = fastest(wall);
  t.p1 = fastest(p1);
  t.p2 = fastest(p2);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isocast GL benchmark: baseline against two-pass, n = 1..N"};
  std::string data = "data", size = "1024x1024", csv_path = "gl_bench.csv",
              which = "ct-skin,ct-bone,mri-brain";
  int n_max = 10, warmup = 1, reps = 3;
  bool hw = false;
  app.add_option("--data", data, "Sample data folder")->capture_default_str();
  app.add_option("--size", size, "Image size WxH")->capture_default_str();
  app.add_option("--n-max", n_max, "Largest n")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--warmup", warmup,
                 "Untimed renders per configuration (the first counts "
                 "samples)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--reps", reps, "Timed renders per configuration (the fastest is kept)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--csv", csv_path, "CSV output")->capture_default_str();
  app.add_option("--models", which, "Models, comma separated")->capture_default_str();
  app.add_flag("--hw-filter", hw, "Hardware trilinear filtering (GL_LINEAR) instead of texelFetch");
  CLI11_PARSE(app, argc, argv);
  try {
    int width = 0, height = 0;
    if (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width < 1 || height < 1)
      throw InputError("--size " + size + ": expected WxH");
    GlOptions options;
    options.hardware_filtering = hw;
    auto renderer = make_gl_renderer(options);
    std::ofstream csv(csv_path);
    if (!csv) throw InputError(csv_path + ": cannot write the file");
    csv << "model,width,height,n,renderer,filter,baseline_ms,ms,pass1_ms,pass2_ms,baseline_wall_ms,"
           "wall_ms,speedup_time,baseline_samples,samples,samples_pass1,samples_pass2,"
           "speedup_samples,hit_miss,hit_miss_share,layer_mismatch,psnr_db,culled_pixels,"
           "inner_pixels,outline_pixels,layer_change_pixels\n";
    bool header = false;
    std::string loaded;
    Volume v;
    for (const Model& m : models(data)) {
      if (("," + which + ",").find("," + m.name + ",") == std::string::npos) continue;
      if (!std::filesystem::exists(m.file)) {
        std::fprintf(stderr, "skipping %s: %s not found (scripts/fetch_data.sh)\n", m.name.c_str(),
                     m.file.c_str());
        continue;
      }
      if (loaded != m.file) v = load_volume(m.file), loaded = m.file;
      CameraParams p;
      p.width = width;
      p.height = height;
      const Camera cam = make_orbit_camera(v, p);  // anterior
      RenderSettings s;
      s.surfaces = m.surfaces;
      const Timed base = measure(*renderer, v, cam, s, warmup, reps);
      if (!header) {
        std::printf("GL renderer: %s; %dx%d, %s filtering, warm-up %d, %d timed reps (fastest)\n\n",
                    base.frame.stats.renderer.c_str(), width, height,
                    hw ? "hardware" : "texelFetch", warmup, reps);
        std::printf(
            "| model | n | baseline ms | two-pass ms (pass 1 + pass 2) | speed-up time | "
            "baseline samples | two-pass samples | speed-up samples | hit/miss %% | "
            "PSNR dB |\n|---|---|---|---|---|---|---|---|---|---|\n");
        header = true;
      }
      s.method = Method::TwoPass;
      for (int n = 1; n <= n_max; ++n) {
        s.n = n;
        const Timed two = measure(*renderer, v, cam, s, warmup, reps);
        const Fidelity fid = compare_frames(two.frame, base.frame, base.frame.stats.step);
        const FrameStats& st = two.frame.stats;
        const double sp_t = two.ms > 0 ? base.ms / two.ms : 0;
        const double sp_s = st.samples ? double(base.frame.stats.samples) / double(st.samples) : 0;
        const double psnr = std::isinf(fid.psnr_db) ? 999.0 : fid.psnr_db;
        std::printf(
            "| %s | %d | %.1f | %.1f (%.1f + %.1f) | %.2fx | %llu | %llu | %.2fx | %.4f | "
            "%.1f |\n",
            m.name.c_str(), n, base.ms, two.ms, two.p1, two.p2, sp_t,
            static_cast<unsigned long long>(base.frame.stats.samples),
            static_cast<unsigned long long>(st.samples), sp_s, 100 * fid.hit_miss_share(), psnr);
        std::fflush(stdout);
        csv << m.name << "," << width << "," << height << "," << n << ",\"" << st.renderer << "\","
            << (hw ? "hardware" : "texelfetch") << "," << base.ms << "," << two.ms << "," << two.p1
            << "," << two.p2 << "," << base.wall << "," << two.wall << "," << sp_t << ","
            << base.frame.stats.samples << "," << st.samples << "," << st.samples_pass1 << ","
            << st.samples_pass2 << "," << sp_s << "," << fid.hit_miss_mismatch << ","
            << fid.hit_miss_share() << "," << fid.layer_mismatch << "," << psnr << ","
            << st.class_pixels[int(PixelClass::Culled)] << ","
            << st.class_pixels[int(PixelClass::Inner)] << ","
            << st.class_pixels[int(PixelClass::Outline)] << ","
            << st.class_pixels[int(PixelClass::LayerChange)] << "\n";
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gl_bench: %s\n", e.what());
    return 2;
  }
}
