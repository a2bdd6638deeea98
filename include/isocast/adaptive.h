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
  // n_max is the contract's: certified, no n loses a pixel, and a large image of a large
  // surface is fastest past 10 (the CT head at 1024²: n = 14-16).
  int n_min = 3, n_max = kMaxN;
  // The paper's uncertified two-pass goes no further: past it T misses more than S, measured at
  // T's own scale, can warn of (at n = 64 a 48x48 image's T is a single texel).
  int n_max_paper = 10;
  int n_start = 3;  // where there is no prediction (predict off, or an image too small)
  // Quality band on S (see AdaptiveController): above s_high n drops; n rises only when the S
  // predicted at n + 1 stays below s_low. Calibrated with growth on (RenderSettings::growth),
  // on 24-frame sequences at 256² and 512² (docs/design.md); without growth a band 3-7x lower
  // keeps n nearer 3, where fewer thin features are lost.
  double s_high = 7.0e-4, s_low = 3.5e-4;
  // Certified frames: also weigh the skipping baseline (every pixel's ray as pass 1 walks its
  // texels' rays) and take it where the model finds it cheaper than two-pass; after
  // `baseline_frames` baseline frames (or as many more as keep the probe's work under 5% of
  // theirs), two-pass is predicted again (a baseline frame has no T to predict two-pass from).
  bool choose_method = true;
  int baseline_frames = 8;
  // The first frame, a new image size, and the frame after a run of baseline frames start from
  // a prediction: a probe, two-pass at n = probe_n on the image shrunk probe_scale times per
  // side, whose T is that of the full image at n = probe_n * probe_scale and whose pass-2
  // counts, scaled by the pixel ratio, are that frame's (AdaptiveController::predict). It costs
  // a few percent of a frame; off, the controller starts at n_start and learns from the frames.
  bool predict = true;
  int probe_scale = 6, probe_n = 3;
  // With predict on, certified frames, where every n draws the same image, take no probe: a new
  // image size starts two-pass at n_start_certified and the frames take it from there (after a
  // run of baseline frames, two-pass at the n the controller had). A probe costs 5-10% of a
  // frame, and on the bench's models its prediction came no nearer the best measured choice than
  // a fixed n = 12 (docs/design.md). probe_certified probes them as the paper's frames are.
  int n_start_certified = 12;
  bool probe_certified = false;
  // Certified two-pass moves to the fastest n only when the model expects it at least this much
  // cheaper than the n it has: the model's estimate from another n is not exact, and a constant
  // input must not make n hop between two near-equal costs.
  double hold_tolerance = 0.05;
};

// Picks frame i+1's n, and the method, from frame i's T analysis and its work counts. Counts,
// not times: the same frame gives the same choice on every run. Certified two-pass loses no
// pixel at any n, so there the quality ceiling is off and n goes straight to n*, when that is
// hold_tolerance cheaper than n: cheaper by the model, or by the work measured when an earlier
// frame of the same view (its work at n within 10%) had n* (a constant input settles, whatever
// the model's error). Otherwise (the paper's method):
//
//   quality ceiling  c = max(n_min, min(n - 1, floor(n * s_high / S)))   if S > s_high
//                        n + 1                                          if S * (n + 1) / n < s_low
//                        n                                              otherwise
//   cost at n = m    cost(m) = (R + Bs) (n/m)^2 + Bc (n/m) + P g(m) / g(n)
//                    with g(m) = 1 + 0.12 ln m
//   fastest n        n* = the m in [n_min, n_max] of least cost(m)
//   next             min(c, n*, n + 1), within [n_min, n_max]
//
// S counts features at T's grid scale; for thin features it grows about linearly with n (their
// length in texels falls as 1/n, the texel count as 1/n^2), hence the predicted S * (n + 1) / n
// and, when S is too high, the drop straight to the n where S would meet s_high: a view that
// turns thin features towards the camera is answered in one frame, not one step a frame.
// Work is in voxel reads' worth, with weights fitted to measured pass times (work_of in
// adaptive.cpp; a cell step of the pyramid counts 4.2, a ray's setup 0.35, a hit's shading 5.2):
// R is pass 1's rays (T's texels fall as 1/m^2), Bs the certified beams' walk steps (as many
// beams), Bc the pyramid cells their boxes cover (a wider beam covers more, so they fall as
// 1/m only), P pass 2's work, which grows as g(m): each pixel starts where its cell's beam
// proves the rays empty, further back for a wider beam.
// Rising one step a frame and the gap between s_low and s_high keep a constant input from
// oscillating.
//
// The method (choose_method, certified frames only: an uncertified two-pass is the paper's
// method, kept as it is): the skipping baseline costs about R * pixels / texels (every pixel's
// ray as pass 1 walks its texels' rays); the next frame is the baseline when that is less than
// both this frame's cost(n) and the best two-pass the model expects, cost(n*). Small images and
// large surfaces, where the beams and T's share of the rays cost more than the culling saves,
// are where the baseline wins.
//
// The prediction (predict): the same model fed by a probe frame instead of the frame before
// (its P as if at m = 10: a probe's pass 2 reads per pixel what a full image's does there);
// certified, n = n* and the baseline where it is cheaper than cost(n*); uncertified, also at
// most the largest n whose S, grown linearly from the probe's, stays under s_low.
class AdaptiveController {
 public:
  explicit AdaptiveController(ControllerParams p = {});
  int n() const { return n_; }
  Method method() const { return method_; }
  const ControllerParams& params() const { return p_; }
  // Whether the next frame of a width x height image should start from a probe (predict on,
  // and this is the first frame, a new image size, or the end of a run of baseline frames).
  bool wants_probe(int width, int height) const;
  // Sets n and the method for the next width x height frame from a probe of it (two-pass at
  // probe.n on an image of probe.width x probe.height, T analysed); returns n.
  int predict(const FrameStats& probe, int width, int height);
  // The same for a certified frame without a probe (probe_certified off): two-pass, at
  // n_start_certified for a new image size, else at the n it had; returns n.
  int start_certified(int width, int height);
  // Feeds frame i's results (T's analysis: two-pass frames only); returns (and keeps) the n
  // for frame i+1, whose method is method().
  int update(const AuxAnalysis& analysis, const FrameStats& stats);
  int fastest_n(const FrameStats& stats) const;  // n* within the bounds
  // The model's work of two-pass at n = m, and of the skipping baseline, from a certified
  // two-pass frame (in voxel reads' worth, as fastest_n counts).
  double twopass_work(const FrameStats& stats, int m) const;
  double baseline_work(const FrameStats& stats) const;

 private:
  // A new image size, or two-pass again after a run of baseline frames: what the frames before
  // measured no longer holds.
  void begin(int width, int height);
  ControllerParams p_;
  int n_;
  Method method_ = Method::TwoPass;
  int baseline_run_ = 0;    // consecutive baseline frames
  double probe_work_ = 0;   // the last probe's own work
  static constexpr double kProbeShare = 0.05;
  int width_ = 0, height_ = 0;  // the image size the prediction or the last frame was for
  bool reprobe_ = false;    // a run of baseline frames ended: predict two-pass again
  // Certified: the work measured at each n the frames of this view have had.
  struct Measured {
    int n;
    double work;
  };
  static constexpr double kViewChange = 0.1;
  std::vector<Measured> measured_;
};

// Two-pass with the controller's n, frame after frame: each frame is rendered with the n chosen
// from the frame before (or predicted by a probe, whose time the frame's time_ms includes; or,
// certified, started at n_start_certified), and
// its stats record T's analysis and the n chosen for the next one.
class AdaptiveRenderer {
 public:
  AdaptiveRenderer(Renderer& renderer, ControllerParams p = {}) : renderer_(renderer), c_(p) {}
  Frame render(const Volume& volume, const Camera& camera, RenderSettings settings);
  // Renders the same view until the controller keeps its n (or max_frames); returns the last
  // frame, and the n of each frame in `history` when given. `--n auto` for a still image.
  // Certified, every n gives the same image, so the first frame, at the predicted n, is the
  // one returned; more frames would change only the time. `on_frame`, when given, sees each
  // frame as it is made (for a progress display).
  Frame settle(const Volume& volume, const Camera& camera, const RenderSettings& settings,
               int max_frames, std::vector<int>* history = nullptr,
               const std::function<void(const Frame&)>& on_frame = {});
  const AdaptiveController& controller() const { return c_; }

 private:
  Renderer& renderer_;
  AdaptiveController c_;
};

}  // namespace isocast
