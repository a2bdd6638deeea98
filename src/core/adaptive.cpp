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

// A frame's work as the model splits it, in voxel reads' worth. The weights are fitted to the
// pass times of 180 one-thread frames here (the full bench's nine models at 512² and 1024², the
// baseline and n = 2..28; docs/design.md): a voxel read of the exact intersection 1 (about
// 4 ns), a trilinear sample 8, a walk's step through the pyramid 4.2, a beam's step 7.2 and each
// pyramid cell its box covers 0.8, a ray's setup 0.35 and a hit's shading 5.2.
struct Work {
  double rays1 = 0;       // pass 1's rays: the work a baseline takes per ray, times the texels
  double beam_steps = 0;  // pass 1's beams
  double beam_cells = 0;
  double pass2 = 0;  // every pixel pass 2 traces
};
constexpr double kSample = 8, kCellStep = 4.2, kBeamStep = 7.2, kBeamCell = 0.8, kRay = 0.35,
                 kHit = 5.2;

// T's texels: the analysis's count, else pass 1's traced pixels.
double texels_of(const FrameStats& s) {
  return double(s.analysis ? s.analysis->aux.texels : s.classes[int(PixelClass::Traced)].pixels);
}

Work work_of(const FrameStats& s) {
  const double sample = s.intersect == Intersect::Exact ? 1 : kSample;
  const double pixels = std::max(1.0, double(s.width) * double(s.height));
  const double texels = texels_of(s);
  // T's hits: the analysis counts them; without it, as many a texel as the image has a pixel.
  const double hits1 =
      s.analysis ? double(s.analysis->aux.hits) : double(s.hit_pixels) * texels / pixels;
  const double cells1 = double(s.pass1.cells - std::min(s.pass1.cells, s.beam_steps));
  Work w;
  w.rays1 = double(s.pass1.samples) * sample + double(s.pass1.reads) + kCellStep * cells1 +
            kRay * texels + kHit * hits1;
  w.beam_steps = kBeamStep * double(s.beam_steps);
  w.beam_cells = kBeamCell * double(s.beam_cells);
  const double cells2 =
      double(s.skip_cells_visited - std::min(s.skip_cells_visited, s.pass1.cells));
  double traced2 = 0;
  for (PixelClass c : {PixelClass::Inner, PixelClass::Outline, PixelClass::LayerChange})
    traced2 += double(s.classes[int(c)].pixels);
  w.pass2 = double(s.pass2.samples) * sample + double(s.pass2.reads) + kCellStep * cells2 +
            kRay * traced2 + kHit * double(s.hit_pixels);
  return w;
}

// The model of one image's two-pass: its work with T at n (not necessarily an integer: a
// probe's T is the full image's at n = probe_n times the probe's scale), pass 2's work as at n2,
// T's texels and the image's pixels.
struct Model {
  Work w;
  double n = 1, n2 = 1, texels = 1, pixels = 0;
};

Model model_of(const FrameStats& s) {
  return {work_of(s), double(s.n), double(s.n), std::max(1.0, texels_of(s)),
          double(s.width) * double(s.height)};
}

// A probe's pass 2 works per pixel as a full image's does at this n (measured on the nine
// models: the probe's reads per inner pixel are those of the full image at n = 8-12).
constexpr double kProbePass2N = 10;

// A probe of a width x height image: pass 1 is the full image's at n = probe.n * scale (the same
// T, the same beams); pass 2's work is the full image's shrunk by the pixel ratio.
Model model_of_probe(const FrameStats& probe, int width, int height) {
  Model m = model_of(probe);
  const double ratio = double(width) * double(height) / std::max(1.0, m.pixels);
  m.w.pass2 *= ratio;
  m.n *= std::sqrt(ratio);
  m.n2 = kProbePass2N;
  m.pixels = double(width) * double(height);
  return m;
}

// Pass 2's work per pixel grows as log n: each pixel starts where its cell's beam proves the
// rays empty, a start that a wider beam sets further back (fitted on the nine models, n = 2..28).
double pass2_growth(double n) {
  return 1 + 0.12 * std::log(n);
}

double twopass_cost(const Model& m, int n) {
  // At n: T's rays and the beams' steps fall as 1/n^2 (there are (m.n/n)^2 as many); the
  // pyramid cells the beams' boxes cover, between 1/n^2 (boxes inside one cell) and constant
  // (boxes many cells wide), about as 1/n.
  const double r = m.n / double(n);
  return (m.w.rays1 + m.w.beam_steps) * r * r + m.w.beam_cells * r +
         m.w.pass2 * pass2_growth(n) / pass2_growth(m.n2);
}

// The fastest n; uncertified (the paper's method) no larger than n_max_paper.
int fastest(const Model& m, const ControllerParams& p, bool certified) {
  const int top = certified ? p.n_max : std::min(p.n_max, p.n_max_paper);
  int best = p.n_min;
  for (int n = p.n_min + 1; n <= top; ++n)
    if (twopass_cost(m, n) < twopass_cost(m, best)) best = n;
  return best;
}

double baseline_cost(const Model& m) {
  return m.w.rays1 / m.texels * m.pixels;
}

}  // namespace

double AdaptiveController::twopass_work(const FrameStats& s, int m) const {
  return twopass_cost(model_of(s), m);
}

int AdaptiveController::fastest_n(const FrameStats& s) const {
  return fastest(model_of(s), p_, s.certified);
}

double AdaptiveController::baseline_work(const FrameStats& s) const {
  return baseline_cost(model_of(s));
}

bool AdaptiveController::wants_probe(int width, int height) const {
  return p_.predict && (reprobe_ || width != width_ || height != height_);
}

void AdaptiveController::begin(int width, int height) {
  width_ = width;
  height_ = height;
  reprobe_ = false;
  baseline_run_ = 0;
  measured_.clear();  // another image, or a view a run of baseline frames away
}

int AdaptiveController::predict(const FrameStats& probe, int width, int height) {
  begin(width, height);
  const Model m = model_of_probe(probe, width, height);
  probe_work_ = twopass_cost(model_of(probe), probe.n);
  int n = fastest(m, p_, probe.certified);
  const AuxAnalysis a = probe.analysis ? probe.analysis->aux : AuxAnalysis{};
  if (!probe.certified && a.s > 0)  // the largest n whose S, linear in n, stays under s_low
    n = std::min(n, int(std::floor(m.n * p_.s_low / a.s)));
  n_ = std::clamp(n, p_.n_min, p_.n_max);
  method_ = p_.choose_method && probe.certified && baseline_cost(m) < twopass_cost(m, n_)
                ? Method::Baseline
                : Method::TwoPass;
  return n_;
}

int AdaptiveController::start_certified(int width, int height) {
  if (width != width_ || height != height_)
    n_ = std::clamp(p_.n_start_certified, p_.n_min, p_.n_max);
  begin(width, height);
  probe_work_ = 0;  // no probe to spread over the baseline frames: they run baseline_frames
  method_ = Method::TwoPass;
  return n_;
}

int AdaptiveController::update(const AuxAnalysis& a, const FrameStats& stats) {
  width_ = stats.width;
  height_ = stats.height;
  if (stats.method == Method::Baseline) {  // hold it a while, then predict (or measure) two-pass
    // A probe as costly next to these frames as on a small image is spread over as many
    // frames as keep it under kProbeShare of them.
    const double frame = work_of(stats).rays1;
    const double run = std::max(double(p_.baseline_frames),
                                frame > 0 ? std::ceil(probe_work_ / (kProbeShare * frame)) : 0.0);
    if (++baseline_run_ >= run) {
      method_ = Method::TwoPass;
      reprobe_ = true;
    }
    return n_;
  }
  baseline_run_ = 0;
  const int n = n_;
  const Model m = model_of(stats);
  const int best = fastest(m, p_, stats.certified);
  if (stats.certified) {  // no n loses a pixel: speed alone decides, in one step
    // The frame's own work is measured, not modelled; one measured in the last frames at
    // another n outranks the model's estimate of it, so that a model that errs either side
    // of two n cannot make n hop between them.
    // The memory holds while the view does: once this n's work has moved by more than
    // kViewChange since it was first measured, every n is measured afresh.
    const double here = twopass_cost(m, stats.n);
    const auto same = std::find_if(measured_.begin(), measured_.end(),
                                   [&](const Measured& e) { return e.n == stats.n; });
    if (same == measured_.end())
      measured_.push_back({stats.n, here});
    else if (std::abs(here - same->work) > kViewChange * same->work)
      measured_ = {{stats.n, here}};
    const auto known = std::find_if(measured_.begin(), measured_.end(),
                                    [&](const Measured& e) { return e.n == best; });
    const double there = known != measured_.end() ? known->work : twopass_cost(m, best);
    if (best != stats.n && there < (1 - p_.hold_tolerance) * here) n_ = best;
  } else {
    int ceiling = n;
    if (a.s > p_.s_high)
      ceiling = std::min(n - 1, int(std::floor(n * p_.s_high / a.s)));
    else if (a.s * (n + 1) / n < p_.s_low)
      ceiling = n + 1;
    n_ = std::clamp(std::min({ceiling, best, n + 1}), p_.n_min, p_.n_max);
  }
  // The baseline where it is cheaper than this frame and than the best two-pass the model
  // expects.
  const double baseline = baseline_cost(m);
  if (p_.choose_method && stats.certified && baseline < twopass_cost(m, stats.n) &&
      baseline < twopass_cost(m, best))
    method_ = Method::Baseline;
  return n_;
}

Frame AdaptiveRenderer::render(const Volume& volume, const Camera& camera,
                               RenderSettings settings) {
  double probe_ms = 0, probe_build_ms = 0;  // the frame's, as the probe built the pyramid
  const ControllerParams& p = c_.params();
  // The probe: the same view on an image probe_scale times smaller, two-pass at probe_n; too
  // small an image (T under 2x2) is not probed, the controller keeps its n. Certified frames
  // start without one (ControllerParams::probe_certified).
  Camera small = camera;
  small.width = (camera.width + p.probe_scale - 1) / p.probe_scale;
  small.height = (camera.height + p.probe_scale - 1) / p.probe_scale;
  const bool wants = c_.wants_probe(camera.width, camera.height);
  if (wants && settings.certify && !p.probe_certified) {
    c_.start_certified(camera.width, camera.height);
  } else if (wants && p.probe_scale > 1 && std::min(small.width, small.height) >= 2 * p.probe_n) {
    RenderSettings ps = settings;
    ps.method = Method::TwoPass;
    ps.n = p.probe_n;
    ps.analyze_aux = true;
    Frame probe = renderer_.render(volume, small, ps);
    if (!probe.stats.analysis) {
      AnalysisStats a;
      a.aux = analyze_aux(probe.aux_layer);
      probe.stats.analysis = a;
    }
    c_.predict(probe.stats, camera.width, camera.height);
    probe_ms = probe.stats.time_ms;
    probe_build_ms = probe.stats.skip_build_ms;
  }
  // The controller's method, on certified settings (the paper's uncertified two-pass stays).
  settings.method = settings.certify ? c_.method() : Method::TwoPass;
  settings.n = c_.n();
  settings.analyze_aux = settings.method == Method::TwoPass;
  Frame f = renderer_.render(volume, camera, settings);
  f.stats.time_ms += probe_ms;
  f.stats.skip_build_ms += probe_build_ms;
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
    // Certified (or the baseline), every n gives the same image: another frame is time only.
    if (baseline || f.stats.certified) break;
    if (f.stats.next_method == Method::TwoPass && f.stats.next_n == f.stats.n) break;
  }
  f.stats.auto_history = ns;
  if (history) *history = ns;
  return f;
}

}  // namespace isocast
