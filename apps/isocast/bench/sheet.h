// An image sheet per model (the paper's Figs. 4 and 6 side by side): the two-pass render at the
// middle n of the list, its pixel classes, then the difference to the baseline at each n.
#pragma once

#include <vector>

#include "isocast/render.h"

namespace isocast::bench {

// Renders the baseline and two-pass at each of `ns` with `renderer` and lays the images out left
// to right with a 4-pixel grey gap.
Image<Rgba8> image_sheet(Renderer& renderer, const Volume& volume, const Camera& camera,
                         const RenderSettings& settings, const std::vector<int>& ns);

}  // namespace isocast::bench
