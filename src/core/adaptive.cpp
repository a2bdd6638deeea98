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

int AdaptiveController::fastest_n(const FrameStats& s) const {
  const double n = s.n;
  const double grows = double(s.classes[int(PixelClass::Outline)].samples +
                              s.classes[int(PixelClass::LayerChange)].samples);
  double pass1 = double(s.pass1.samples) * n * n;
  double band = grows / n;
  if (s.certified && s.pass2.samples > 0) {
    // Certified, pass 1 also walks every cell's beam through the pyramid, work that falls as
    // 1/n^2 with T and that samples do not count. A cell step of pass 2 counts as much as a
    // sample (a voxel cell's range reads its 8 voxels, as a trilinear sample does), one of pass
    // 1 (its marches and the beams, whose steps check the box of cells a beam spans) as three:
    // measured best on the quick bench (docs/design.md). The band's share of pass 2's cell
    // steps is its share of pass 2's samples.
    const double cells2 =
        double(s.skip_cells_visited - std::min(s.skip_cells_visited, s.pass1.cells));
    pass1 = double(s.pass1.samples + 3 * s.pass1.cells) * n * n;
    band = grows * (1 + cells2 / double(s.pass2.samples)) / n;
  }
  if (band <= 0) return p_.n_max;
  const double best = std::cbrt(2 * pass1 / band);
  return std::clamp(int(std::lround(best)), p_.n_min, p_.n_max);
}

int AdaptiveController::update(const AuxAnalysis& a, const FrameStats& stats) {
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
  return n_;
}

Frame AdaptiveRenderer::render(const Volume& volume, const Camera& camera,
                               RenderSettings settings) {
  settings.method = Method::TwoPass;
  settings.n = c_.n();
  settings.analyze_aux = true;
  Frame f = renderer_.render(volume, camera, settings);
  if (!f.stats.analysis) {  // a backend that leaves the analysis to us
    AnalysisStats a;
    a.aux = analyze_aux(f.aux_layer);
    f.stats.analysis = a;
  }
  f.stats.next_n = c_.update(f.stats.analysis->aux, f.stats);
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
    ns.push_back(f.stats.n);
    if (on_frame) on_frame(f);
    if (f.stats.next_n == f.stats.n) break;
  }
  f.stats.auto_history = ns;
  if (history) *history = ns;
  return f;
}

}  // namespace isocast
