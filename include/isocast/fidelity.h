// Fidelity of a render against the baseline rendered with the same camera, size and step
// (algorithm.md §5). Every backend and the benchmark use it.
#pragma once

#include <cstdint>
#include <string>

#include "isocast/image.h"
#include "isocast/render.h"

namespace isocast {

struct Fidelity {
  std::uint64_t pixels = 0;
  std::uint64_t hit_miss_mismatch = 0;                           // one hit where the other missed
  std::uint64_t layer_mismatch = 0;                              // both hit, different first layer
  double max_depth_error_steps = 0, mean_depth_error_steps = 0;  // both hit the same layer
  double max_color_error = 0, mean_color_error = 0;              // RGB, 0..255, per channel
  double psnr_db = 0;               // +inf when the colours are identical
  std::uint64_t pixels_over_2 = 0;  // any channel differs by more than 2/255
  double share_over_2 = 0;

  double hit_miss_share() const { return pixels ? double(hit_miss_mismatch) / pixels : 0; }
  bool identical() const {
    return max_color_error == 0 && hit_miss_mismatch == 0 && layer_mismatch == 0 &&
           max_depth_error_steps == 0;
  }
  std::string to_json() const;  // psnr_db is null when the colours are identical
};

// `step` converts depth differences to lattice steps. Frames must have the same size.
Fidelity compare_frames(const Frame& test, const Frame& reference, double step);

// The paper's Fig. 6 e-g: black where equal, colour differences amplified by `gain`, hit/miss
// mismatches in magenta and layer mismatches in yellow.
Image<Rgba8> difference_image(const Frame& test, const Frame& reference, float gain = 8);

// The paper's Fig. 4: culled blue (with texel rays that missed), outline red, layer change
// white, the rest as rendered.
Image<Rgba8> class_image(const Frame& frame);

// T as a picture: first-hit depth as brightness (near is bright), tinted by layer; misses black.
Image<Rgba8> aux_image(const Frame& frame);

}  // namespace isocast
