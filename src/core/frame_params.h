// The frame as the kernels read it (shaders/contract.h FrameParams), built on the host in double
// from the Camera and the volume's geometry and rounded to float once; both backends use it.
#pragma once

#include "isocast/render.h"
#include "shaders/contract.h"

namespace isocast {

// Validates the settings (validate_settings) and builds the frame. `value_scale` divides the
// isovalues: the GL backend's filtered path samples normalized values (1 otherwise).
shader::FrameParams make_frame_params(const Volume& volume, const Camera& camera,
                                      const RenderSettings& settings, double value_scale = 1);

// T's extent along an image side of `pixels` pixels: texels cover pixels 0..n*(T-1), with one
// more where the image does not end on a texel, so that every pixel is bracketed.
int aux_extent(int pixels, int n);

}  // namespace isocast
