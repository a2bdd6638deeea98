// The adaptive choice of n (algorithm.md §3): the analysis of T into lone and tooth texels, and
// the controller that picks the next frame's n from it.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "isocast/image.h"
#include "isocast/render.h"

namespace isocast {

AuxAnalysis analyze_aux(const Image<std::int8_t>& aux_layer);

struct ControllerParams {
  // n_min is a quality floor: below 3 two-pass still loses what T cannot see, and costs 1.5-2x
  // more (docs/benchmarks.md), so the controller never buys exactness that way by default.
  int n_min = 3, n_max = 10;
  int n_start = 3;
  // Quality band on S (see AdaptiveController): above s_high n drops; n rises only when the S
  // predicted at n + 1 stays below s_low. Calibrated with growth on (RenderSettings::growth),
  // on 24-frame sequences at 256² and 512² (docs/design.md); without growth a band 3-7x lower
  // keeps n nearer 3, where fewer thin features are lost.
  double s_high = 7.0e-4, s_low = 3.5e-4;
  // Certified frames: also weigh the skipping baseline (every pixel's ray as pass 1 walks its
  // texels' rays) and take it where the model finds it cheaper than two-pass at the next n;
  // after `baseline_frames` baseline frames, two-pass is measured again (a baseline frame has
  // no T to predict two-pass from).
  bool choose_method = true;
  int baseline_frames = 8;
};

// Picks frame i+1's n, and the method, from frame i's T analysis and its work counts. Counts,
// not times: the same frame gives the same choice on every run. Certified two-pass loses no
// pixel at any n, so there the quality ceiling is off (c = n + 1). Otherwise:
//
//   quality ceiling  c = max(n_min, min(n - 1, floor(n * s_high / S)))   if S > s_high
//                        n + 1                                          if S * (n + 1) / n < s_low
//                        n                                              otherwise
//   cost at n = m    cost(m) = (R + Bs) (n/m)^2 + Bc (n/m) + I + O (m/n)
//   fastest n        n* = the m in [n_min, n_max] of least cost(m)
//   next             min(c, n*, n + 1), within [n_min, n_max]
//
// S counts features at T's grid scale; for thin features it grows about linearly with n (their
// length in texels falls as 1/n, the texel count as 1/n^2), hence the predicted S * (n + 1) / n
// and, when S is too high, the drop straight to the n where S would meet s_high: a view that
// turns thin features towards the camera is answered in one frame, not one step a frame.
// Work is in units of a sample's worth (work_of in adaptive.cpp; a voxel read of the exact
// intersection counts 1/8, a cell step 1): R is pass 1's rays (T's texels fall as 1/m^2), Bs
// the certified beams' walk steps (as many beams), Bc the cells their boxes cover (a wider
// beam covers more, so they fall as 1/m only), O pass 2's outline and layer-change work (bands
// that widen as m), I its inner work (about constant); pass 2 also counts 4 a pixel it traces.
// Rising one step a frame and the gap between s_low and s_high keep a constant input from
// oscillating.
//
// The method (choose_method, certified frames only: an uncertified two-pass is the paper's
// method, kept as it is): the skipping baseline costs about R * pixels / texels (every pixel's
// ray as pass 1 walks its texels' rays); the next frame is the baseline when that is less than
// both this frame's cost(n) and the best two-pass the model expects, cost(n*). Small images and
// large surfaces, where the beams and T's share of the rays cost more than the culling saves,
// are where the baseline wins.
class AdaptiveController {
 public:
  explicit AdaptiveController(ControllerParams p = {});
  int n() const { return n_; }
  Method method() const { return method_; }
  // Feeds frame i's results (T's analysis: two-pass frames only); returns (and keeps) the n
  // for frame i+1, whose method is method().
  int update(const AuxAnalysis& analysis, const FrameStats& stats);
  int fastest_n(const FrameStats& stats) const;  // n* within the bounds
  // The model's work of two-pass at n = m, and of the skipping baseline, from a certified
  // two-pass frame (in samples' worth, as fastest_n counts).
  double twopass_work(const FrameStats& stats, int m) const;
  double baseline_work(const FrameStats& stats) const;

 private:
  ControllerParams p_;
  int n_;
  Method method_ = Method::TwoPass;
  int baseline_run_ = 0;  // consecutive baseline frames
};

// Two-pass with the controller's n, frame after frame: each frame is rendered with the n chosen
// from the frame before, and its stats record T's analysis and the n chosen for the next one.
class AdaptiveRenderer {
 public:
  AdaptiveRenderer(Renderer& renderer, ControllerParams p = {}) : renderer_(renderer), c_(p) {}
  Frame render(const Volume& volume, const Camera& camera, RenderSettings settings);
  // Renders the same view until the controller keeps its n (or max_frames); returns the last
  // frame, and the n of each frame in `history` when given. `--n auto` for a still image.
  // `on_frame`, when given, sees each frame as it is made (for a progress display).
  Frame settle(const Volume& volume, const Camera& camera, const RenderSettings& settings,
               int max_frames, std::vector<int>* history = nullptr,
               const std::function<void(const Frame&)>& on_frame = {});
  const AdaptiveController& controller() const { return c_; }

 private:
  Renderer& renderer_;
  AdaptiveController c_;
};

}  // namespace isocast
