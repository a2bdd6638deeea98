// Google Benchmark micro-benchmarks of the CPU backend's hot kernels: trilinear
// sampling, two-pass pass 1 and pass 2 on one tile (the calls render_twopass makes per tile),
// and the lone/tooth analysis of T; and `isocast info`'s exact percentiles of a CT-sized
// volume. Single-threaded; the frame-level figures are render_bench's.
//
//   micro_bench [--data=DIR] [--benchmark_filter=REGEX] [--benchmark_format=json]
//               [--benchmark_out=FILE] ...
//
// The passes use the CT head's skin (DIR/ct/cranium.nrrd, anterior, 1024x1024) when present,
// else the built-in torus. Counters: samples/s (trilinear fetches), items/s (rays or pixels).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cpu/methods.h"
#include "core/parallel_tiles.h"
#include "isocast/adaptive.h"
#include "isocast/builtin.h"
#include "isocast/histogram.h"
#include "isocast/io.h"

namespace {

using namespace isocast;

constexpr int kImageSize = 1024;
constexpr int kTile = 16;  // pixels or texels per side, as render_twopass's tiles

// --- Trilinear sampling ---------------------------------------------------------------------

constexpr int kSamplingSide = 256;  // 16 MiB (uint8) to 64 MiB (float32): beyond the caches

template <class T>
const Volume& sampling_volume(ScalarType type) {
  static const Volume v = [&] {
    Volume out = Volume::allocate({kSamplingSide, kSamplingSide, kSamplingSide}, type);
    T* data = out.as<T>();
    for (std::size_t i = 0; i < out.voxel_count(); ++i) data[i] = T((i * 2654435761u) >> 25);
    return out;
  }();
  return v;
}

// 16x16 parallel rays marched at half a voxel (a tile's rays, one after the other), or as many
// positions uniformly at random.
std::vector<glm::vec3> sample_positions(bool coherent) {
  constexpr int kRays = kTile * kTile, kSteps = 400;
  std::vector<glm::vec3> p;
  p.reserve(std::size_t(kRays) * kSteps);
  if (coherent) {
    const glm::vec3 d{0.14f, 0.09f, 0.47f};  // |d| = 0.5 voxel
    for (int r = 0; r < kRays; ++r)
      for (int k = 0; k < kSteps; ++k)
        p.push_back(glm::vec3{20.0f + float(r % kTile), 20.0f + float(r / kTile), 10.0f} +
                    d * float(k));
  } else {
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> u(0, kSamplingSide - 1);
    for (int i = 0; i < kRays * kSteps; ++i) p.push_back({u(rng), u(rng), u(rng)});
  }
  return p;
}

template <class T>
void bm_trilinear(benchmark::State& state, ScalarType type, bool coherent) {
  const cpu::Sampler<T> sampler(sampling_volume<T>(type));
  const std::vector<glm::vec3> positions = sample_positions(coherent);
  float sum = 0;
  for (auto _ : state) {
    for (const glm::vec3& p : positions) sum += sampler.sample(p);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["samples"] = benchmark::Counter(
      double(state.iterations()) * double(positions.size()), benchmark::Counter::kIsRate);
}

// --- Two-pass tiles and T ---------------------------------------------------------------------

struct Model {
  std::string name;
  Volume volume;
  std::vector<Surface> surfaces;
};

Model load_model(const std::string& data) {
  const std::string ct = data + "/ct/cranium.nrrd";
  if (std::filesystem::exists(ct))
    return {"ct-skin", load_volume(ct), {{-400, {0.91f, 0.77f, 0.66f, 1}}}};
  std::fprintf(stderr, "micro_bench: %s not found (scripts/fetch_data.sh): using the torus\n",
               ct.c_str());
  BuiltinVolume torus = make_builtin("torus");
  return {"torus", std::move(torus.volume), torus.surfaces};
}

const Model* g_model = nullptr;

// Calls f(sampler) with the sampler of the model's scalar type.
template <class F>
void with_sampler(F&& f) {
  visit_scalar(g_model->volume, [&](const auto* data) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
    f(cpu::Sampler<T>(g_model->volume));
  });
}

// One two-pass frame at n, rendered once by render_twopass; the benchmarks re-run
// single tiles of it. Tiles are 16x16 pixels on the 16-pixel grid, so n must divide 16.
struct Scene {
  cpu::FrameSetup setup;
  cpu::AuxImage aux;
  Frame frame;
  int inner_tile[2] = {0, 0}, outline_tile[2] = {0, 0};  // top-left pixels of the busiest tiles
};

const Scene& scene(int n) {
  static std::map<int, std::unique_ptr<Scene>> scenes;
  std::unique_ptr<Scene>& s = scenes[n];
  if (s) return *s;
  s = std::make_unique<Scene>();
  CameraParams cp;
  cp.width = cp.height = kImageSize;
  RenderSettings rs;
  rs.surfaces = g_model->surfaces;
  rs.method = Method::TwoPass;
  rs.n = n;
  rs.growth = false;
  s->setup = cpu::make_frame_setup(g_model->volume, make_orbit_camera(g_model->volume, cp), rs);
  std::vector<cpu::Counters> counters(resolve_threads(0));
  cpu::PassTimes times;
  Frame& f = s->frame;
  f.color = Image<Rgba8>(kImageSize, kImageSize);
  f.depth = Image<float>(kImageSize, kImageSize, kMissDepth);
  f.layer = Image<std::int8_t>(kImageSize, kImageSize, kMissLayer);
  f.pixel_class = Image<std::uint8_t>(kImageSize, kImageSize);
  cpu::GrowthTotals growth;
  cpu::render_twopass(g_model->volume, s->setup, rs, int(counters.size()), f, counters, times,
                      growth, &s->aux);

  int best_inner = -1, best_outline = -1;
  for (int y0 = 0; y0 < kImageSize; y0 += kTile)
    for (int x0 = 0; x0 < kImageSize; x0 += kTile) {
      int inner = 0, outline = 0;
      for (int y = y0; y < y0 + kTile; ++y)
        for (int x = x0; x < x0 + kTile; ++x) {
          inner += f.pixel_class.at(x, y) == std::uint8_t(PixelClass::Inner);
          outline += f.pixel_class.at(x, y) == std::uint8_t(PixelClass::Outline);
        }
      if (inner > best_inner) best_inner = inner, s->inner_tile[0] = x0, s->inner_tile[1] = y0;
      if (outline > best_outline)
        best_outline = outline, s->outline_tile[0] = x0, s->outline_tile[1] = y0;
    }
  return *s;
}

// Pass 1 on the 16x16 texels at the centre of T.
void bm_pass1_tile(benchmark::State& state, int n) {
  const Scene& sc = scene(n);
  cpu::AuxImage aux = sc.aux;
  const int i0 = aux.width / 2 - kTile / 2, j0 = aux.height / 2 - kTile / 2;
  std::uint64_t samples = 0;
  with_sampler([&](const auto& sampler) {
    for (auto _ : state) {
      cpu::Counters c;
      cpu::trace_aux_tile(sampler, sc.setup, i0, j0, i0 + kTile, j0 + kTile, aux, c);
      samples += c.samples_pass1;
    }
  });
  state.SetItemsProcessed(state.iterations() * kTile * kTile);  // rays
  state.counters["samples"] = benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
  state.counters["samples_per_ray"] = double(samples) / double(state.iterations() * kTile * kTile);
}

// Pass 2 on the 16x16 pixels (16/n x 16/n cells) with the most inner or outline pixels.
void bm_pass2_tile(benchmark::State& state, int n, bool outline) {
  const Scene& sc = scene(n);
  Frame frame = sc.frame;
  const int* tile = outline ? sc.outline_tile : sc.inner_tile;
  const int i0 = tile[0] / n, j0 = tile[1] / n, cells = kTile / n;
  std::uint64_t samples = 0;
  with_sampler([&](const auto& sampler) {
    for (auto _ : state) {
      cpu::Counters c;
      cpu::shade_cell_tile(sampler, sc.setup, sc.aux, i0, j0, i0 + cells, j0 + cells, frame, c);
      samples += c.samples_pass2;
    }
  });
  state.SetItemsProcessed(state.iterations() * kTile * kTile);  // pixels
  state.counters["samples"] = benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
  state.SetLabel("pixels " + std::to_string(tile[0]) + "," + std::to_string(tile[1]));
}

void bm_analyze_aux(benchmark::State& state, int n) {
  const Image<std::int8_t>& t = scene(n).frame.aux_layer;
  for (auto _ : state) benchmark::DoNotOptimize(analyze_aux(t));
  state.SetItemsProcessed(state.iterations() * std::int64_t(t.pixels.size()));  // texels
  state.SetLabel("T " + std::to_string(t.width) + "x" + std::to_string(t.height));
}

// --- Exact percentiles ---------------------------------------------------------------------

// 512x512x300, as a CT series: 40% padding at -1024, the rest soft tissue and bone around it;
// whole numbers as int16 (one counting pass), continuous as float32 (two passes).
template <class T>
const Volume& percentile_volume(ScalarType type) {
  static const Volume v = [&] {
    Volume out = Volume::allocate({512, 512, 300}, type);
    std::mt19937 rng(7);
    std::normal_distribution<double> tissue(40, 400);
    T* data = out.as<T>();
    for (std::size_t i = 0; i < out.voxel_count(); ++i)
      data[i] = i % 5 < 2 ? T(-1024) : T(std::clamp(tissue(rng), -1024.0, 3071.0));
    return out;
  }();
  return v;
}

template <class T>
void bm_percentiles(benchmark::State& state, ScalarType type) {
  const Volume& v = percentile_volume<T>(type);
  const std::vector<double> percents = {1, 5, 25, 50, 75, 95, 99};  // isocast info's
  for (auto _ : state) benchmark::DoNotOptimize(exact_percentiles(v, percents));
  state.SetItemsProcessed(state.iterations() * std::int64_t(v.voxel_count()));  // voxels
}

template <class T>
void register_trilinear(const std::string& type_name, ScalarType type) {
  for (bool coherent : {true, false}) {
    const std::string name = "trilinear/" + type_name + (coherent ? "/coherent" : "/random");
    benchmark::RegisterBenchmark(name.c_str(), bm_trilinear<T>, type, coherent);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::string data = ISOCAST_SOURCE_DIR "/data";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--data=", 0) != 0) {
      std::fprintf(stderr, "micro_bench: unknown argument %s\n", argv[i]);
      return 2;
    }
    data = arg.substr(7);
  }
  const Model model = load_model(data);
  g_model = &model;

  register_trilinear<std::uint8_t>("uint8", ScalarType::UInt8);
  register_trilinear<std::int16_t>("int16", ScalarType::Int16);
  register_trilinear<float>("float32", ScalarType::Float32);
  const std::string prefix = "/" + model.name + "/";
  for (int n : {4, 8}) {
    const std::string suffix = "n:" + std::to_string(n);
    benchmark::RegisterBenchmark(("pass1_tile" + prefix + suffix).c_str(), bm_pass1_tile, n);
    benchmark::RegisterBenchmark(("pass2_tile" + prefix + "inner/" + suffix).c_str(), bm_pass2_tile,
                                 n, false);
    benchmark::RegisterBenchmark(("pass2_tile" + prefix + "outline/" + suffix).c_str(),
                                 bm_pass2_tile, n, true);
  }
  for (int n = 3; n <= 10; ++n)
    benchmark::RegisterBenchmark(("analyze_aux" + prefix + "1024/n:" + std::to_string(n)).c_str(),
                                 bm_analyze_aux, n);
  benchmark::RegisterBenchmark("percentiles/int16/512x512x300", bm_percentiles<std::int16_t>,
                               ScalarType::Int16);
  benchmark::RegisterBenchmark("percentiles/float32/512x512x300", bm_percentiles<float>,
                               ScalarType::Float32);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
