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

// A frame's work as the model splits it, in units of one sample's worth (measured: about
// 36 ns a unit on one core here; docs/design.md). A trilinear sample and a walk's cell step
// count 1, a voxel read of the exact intersection 1/8 (a voxel cell's test reads 8 voxels), a
// beam's walk step 1/2 and each cell its box covers 1/4, and pass 2's per-pixel work (the
// ray, the cell's classification, the certified start) 4 a pixel it traces.
struct Work {
  double rays1 = 0;       // pass 1's rays: the work a baseline takes per ray, times the texels
  double beam_steps = 0;  // pass 1's beams
  double beam_cells = 0;
  double inner = 0;       // pass 2 but the band: about constant in n
  double band = 0;        // pass 2's outline and layer-change pixels: bands that widen as n
};
constexpr double kBeamStep = 0.5, kBeamCell = 0.25, kPass2Pixel = 4;

Work work_of(const FrameStats& s) {
  const double unit = s.intersect == Intersect::Exact ? 1.0 / 8 : 1.0;
  Work w;
  const double cells1 = double(s.pass1.cells - std::min(s.pass1.cells, s.beam_steps));
  w.rays1 = double(s.pass1.samples + s.pass1.reads) * unit + cells1;
  w.beam_steps = kBeamStep * double(s.beam_steps);
  w.beam_cells = kBeamCell * double(s.beam_cells);
  // Pass 2's cell steps are shared by its classes as their work is.
  const double work2 = double(s.pass2.samples + s.pass2.reads) * unit;
  const double cells2 = double(s.skip_cells_visited - std::min(s.skip_cells_visited, s.pass1.cells));
  const double scale = work2 > 0 ? 1 + cells2 / work2 : 1;
  const ClassStats& o = s.classes[int(PixelClass::Outline)];
  const ClassStats& l = s.classes[int(PixelClass::LayerChange)];
  const ClassStats& i = s.classes[int(PixelClass::Inner)];
  w.band = double(o.samples + l.samples) * unit * scale + kPass2Pixel * double(o.pixels + l.pixels);
  w.inner = double(i.samples) * unit * scale + kPass2Pixel * double(i.pixels);
  return w;
}

}  // namespace

double AdaptiveController::twopass_work(const FrameStats& s, int m) const {
  // At n = m: T's rays and the beams' steps fall as 1/m^2 (there are (n/m)^2 as many); the
  // cells a beam's box covers grow as the beam widens, so their total falls as 1/m only; the
  // band widens as m.
  const Work w = work_of(s);
  const double r = double(s.n) / double(m);
  return (w.rays1 + w.beam_steps) * r * r + w.beam_cells * r + w.inner + w.band / r;
}

int AdaptiveController::fastest_n(const FrameStats& s) const {
  int best = p_.n_min;
  for (int m = p_.n_min + 1; m <= p_.n_max; ++m)
    if (twopass_work(s, m) < twopass_work(s, best)) best = m;
  return best;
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
  // The baseline where it is cheaper than this frame and than the best two-pass the model
  // expects (where n is heading): a settle that starts at a small n does not leave two-pass
  // for a baseline that the larger n would beat.
  const double baseline = baseline_work(stats);
  if (p_.choose_method && stats.certified && baseline < twopass_work(stats, n) &&
      baseline < twopass_work(stats, fastest_n(stats)))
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
