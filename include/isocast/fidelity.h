// Fidelity of a render against the baseline rendered with the same camera, size and step
// (algorithm.md §5). Every backend and the benchmark use it.
#pragma once

#include <cstdint>
#include <string>

#include "isocast/image.h"
#include "isocast/render.h"

namespace isocast {

// `step` converts depth differences to lattice steps. Frames must have the same size.
Fidelity compare_frames(const Frame& test, const Frame& reference, double step);

// What `baseline` cost against `test`, a render of the same view (baseline / test, in samples
// and in time; the times without the min-max pyramid's build, which the first of them pays).
Speedup speedup_over(const Frame& test, const Frame& baseline);

// `test` against `plain`, the plain baseline of the same view (skip none): the fidelity and the
// speed-up over it; `skipping`, when given, the skipping baseline's speed-up too.
Comparison compare_with_baseline(const Frame& test, const Frame& plain,
                                 const Frame* skipping = nullptr);

// Renders the baselines of `frame`'s view with `renderer` (`settings` as the frame was made,
// the method set to the baseline): the plain one, the reference, and, when `settings` skip, the
// skipping one; compares `frame` with them. `plain_out`, when given, receives the plain frame.
Comparison compare_with_baselines(Renderer& renderer, const Volume& volume, const Camera& camera,
                                  const RenderSettings& settings, const Frame& frame,
                                  Frame* plain_out = nullptr);

// The settings of the exact full traversal of a view rendered with `settings`: the exact
// intersection, the baseline method, skipping (which draws it bit for bit).
RenderSettings exact_reference_settings(const RenderSettings& settings);

// Renders the exact full traversal of `frame`'s view and compares `frame` with it, the depth
// in the frame's steps: what a sampled frame steps over, 0 for an exact one. The exact frame
// goes to `exact_out` when given.
Fidelity compare_with_exact(Renderer& renderer, const Volume& volume, const Camera& camera,
                            const RenderSettings& settings, const Frame& frame,
                            Frame* exact_out = nullptr);

// The paper's Fig. 6 e-g: black where equal, colour differences amplified by `gain`, hit/miss
// mismatches in magenta, layer mismatches in yellow, and pixels of the same surface more than a
// step (the reference's) too deep or too near in cyan.
Image<Rgba8> difference_image(const Frame& test, const Frame& reference, float gain = 8);

// The paper's Fig. 4: culled blue (with texel rays that missed), outline red, layer change
// white, the rest as rendered.
Image<Rgba8> class_image(const Frame& frame);

// T as a picture: first-hit depth as brightness (near is bright), tinted by layer; misses black.
Image<Rgba8> aux_image(const Frame& frame);

}  // namespace isocast
