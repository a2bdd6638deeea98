// The adaptive choice of n: Belyaev et al. 2018, section 3 ("lone" and "tooth" texels); the
// controller's formula is ours (the paper's is missing from our copy), see adaptive.h.
#include "isocast/adaptive.h"

#include <algorithm>
#include <cmath>

namespace isocast {

AuxAnalysis analyze_aux(const Image<std::int8_t>& t) {
  AuxAnalysis a;
  a.texels = t.pixels.size();
  auto hit = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < t.width && y < t.height && t.at(x, y) != kMissLayer;
  };
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      if (!hit(x, y)) continue;
      ++a.hits;
      const int neighbours = hit(x - 1, y) + hit(x + 1, y) + hit(x, y - 1) + hit(x, y + 1);
      a.lone += neighbours == 0;
      a.tooth += neighbours == 1;
    }
  a.s = a.texels ? double(a.lone + a.tooth) / double(a.texels) : 0;
  return a;
}

AdaptiveController::AdaptiveController(ControllerParams p)
    : p_(p), n_(std::clamp(p.n_start, p.n_min, p.n_max)) {}

namespace {

// A frame's work split as the model needs it, in samples' worth: with the exact intersection
// its voxel reads count 1/8 (a voxel cell's test reads 8 voxels, as a trilinear sample does).
struct Work {
  double pass1 = 0, pass2 = 0, band = 0, rays1 = 0;
};
Work work_of(const FrameStats& s) {
  const double unit = s.intersect == Intersect::Exact ? 1.0 / 8 : 1.0;
  Work w;
  w.pass1 = double(s.pass1.samples + s.pass1.reads) * unit;
  w.pass2 = double(s.pass2.samples + s.pass2.reads) * unit;
  w.band = double(s.classes[int(PixelClass::Outline)].samples +
                  s.classes[int(PixelClass::LayerChange)].samples) *
           unit;
  w.rays1 = w.pass1 + double(s.pass1.cells - std::min(s.pass1.cells, s.beam_cells));
  if (s.certified && w.pass2 > 0) {
    // Certified, pass 1 also walks every cell's beam through the pyramid, work that falls as
    // 1/n^2 with T and that samples do not count. A cell step of pass 2 counts as much as a
    // sample (a voxel cell's range reads its 8 voxels, as a trilinear sample does), one of pass
    // 1 (its marches and the beams, whose steps check the box of cells a beam spans) as three:
    // measured best on the quick bench (docs/design.md). The band's share of pass 2's cell
    // steps is its share of pass 2's work.
    const double cells2 =
        double(s.skip_cells_visited - std::min(s.skip_cells_visited, s.pass1.cells));
    w.band *= 1 + cells2 / w.pass2;
    w.pass2 += cells2;
    w.pass1 += 3 * double(s.pass1.cells);
  }
  return w;
}

}  // namespace

int AdaptiveController::fastest_n(const FrameStats& s) const {
  const double n = s.n;
  const Work w = work_of(s);
  const double pass1 = w.pass1 * n * n;
  const double band = w.band / n;
  if (band <= 0) return p_.n_max;
  const double best = std::cbrt(2 * pass1 / band);
  return std::clamp(int(std::lround(best)), p_.n_min, p_.n_max);
}

double AdaptiveController::twopass_work(const FrameStats& s, int m) const {
  const double n = s.n;
  const Work w = work_of(s);
  return w.pass1 * n * n / (double(m) * m) + (w.pass2 - w.band) + w.band * m / n;
}

double AdaptiveController::baseline_work(const FrameStats& s) const {
  const double texels = std::max(1.0, double(s.analysis ? s.analysis->aux.texels : 0));
  return work_of(s).rays1 / texels * double(s.width) * double(s.height);
}

int AdaptiveController::update(const AuxAnalysis& a, const FrameStats& stats) {
  if (stats.method == Method::Baseline) {  // hold it a while, then measure two-pass again
    if (++baseline_run_ >= p_.baseline_frames) method_ = Method::TwoPass;
    return n_;
  }
  baseline_run_ = 0;
  const int n = n_;
  int ceiling = n;
  if (stats.certified)  // no n loses a pixel: speed alone decides
    ceiling = n + 1;
  else if (a.s > p_.s_high)
    ceiling = std::min(n - 1, int(std::floor(n * p_.s_high / a.s)));
  else if (a.s * (n + 1) / n < p_.s_low)
    ceiling = n + 1;
  const int target = std::min({ceiling, fastest_n(stats), n + 1});
  n_ = std::clamp(target, p_.n_min, p_.n_max);
  if (p_.choose_method && stats.certified && baseline_work(stats) < twopass_work(stats, n_))
    method_ = Method::Baseline;
  return n_;
}

Frame AdaptiveRenderer::render(const Volume& volume, const Camera& camera,
                               RenderSettings settings) {
  // The controller's method, on certified settings (the paper's uncertified two-pass stays).
  settings.method = settings.certify ? c_.method() : Method::TwoPass;
  settings.n = c_.n();
  settings.analyze_aux = settings.method == Method::TwoPass;
  Frame f = renderer_.render(volume, camera, settings);
  if (settings.method == Method::TwoPass && !f.stats.analysis) {  // the analysis is ours to do
    AnalysisStats a;
    a.aux = analyze_aux(f.aux_layer);
    f.stats.analysis = a;
  }
  f.stats.next_n = c_.update(f.stats.analysis ? f.stats.analysis->aux : AuxAnalysis{}, f.stats);
  f.stats.next_method = settings.certify ? c_.method() : Method::TwoPass;
  return f;
}

Frame AdaptiveRenderer::settle(const Volume& volume, const Camera& camera,
                               const RenderSettings& settings, int max_frames,
                               std::vector<int>* history,
                               const std::function<void(const Frame&)>& on_frame) {
  Frame f;
  std::vector<int> ns;
  for (int i = 0; i < std::max(1, max_frames); ++i) {
    f = render(volume, camera, settings);
    const bool baseline = f.stats.method == Method::Baseline;
    ns.push_back(baseline ? 0 : f.stats.n);
    if (on_frame) on_frame(f);
    if (baseline ? f.stats.next_method == Method::Baseline
                 : f.stats.next_method == Method::TwoPass && f.stats.next_n == f.stats.n)
      break;
  }
  f.stats.auto_history = ns;
  if (history) *history = ns;
  return f;
}

}  // namespace isocast
