// The per-frame constants of the GL kernels (shaders/shared.h FrameParams), built on the host in
// double from the Camera and the volume's geometry, exactly as the CPU's make_frame_setup and
// make_ray do, and rounded to float once.
#pragma once

#include "isocast/render.h"
#include "shaders/shared.h"

namespace isocast::gl {

// Validates the settings as the CPU backend does (InputError for no surface, too many, bad
// refinement count, n or footprint). `value_scale` divides the isovalues (the filtered path
// samples normalized values; 1 otherwise).
shared::FrameParams make_frame_params(const Volume& volume, const Camera& camera,
                                      const RenderSettings& settings, double value_scale);

// T's extent along an image side of `pixels` pixels: texels cover pixels 0..n*(T-1), with one
// more where the image does not end on a texel (as the CPU's aux_extent).
int aux_extent(int pixels, int n);

}  // namespace isocast::gl
