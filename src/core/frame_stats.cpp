// The statistics object every backend fills, as the JSON `--stats` writes.
#include <nlohmann/json.hpp>

#include "isocast/render.h"

namespace isocast {

std::string FrameStats::to_json() const {
  nlohmann::ordered_json j;
  j["backend"] = backend;
  j["renderer"] = renderer;
  j["method"] = method;
  j["width"] = width;
  j["height"] = height;
  j["n"] = n;
  j["threads"] = threads;
  if (bricks > 0) j["bricks"] = bricks;
  j["step"] = step;
  j["samples"] = samples;
  j["samples_pass1"] = samples_pass1;
  j["samples_pass2"] = samples_pass2;
  j["samples_shading"] = samples_shading;
  j["hit_pixels"] = hit_pixels;
  j["rescued_pixels"] = rescued_pixels;
  j["grown_pixels"] = grown_pixels;
  j["grown_hits"] = grown_hits;
  j["growth_rounds"] = growth_rounds;
  j["samples_per_pixel"] = width * height > 0 ? double(samples) / (double(width) * height) : 0.0;
  nlohmann::ordered_json classes;
  for (int i = 0; i < kPixelClassCount; ++i)
    classes[pixel_class_name(PixelClass(i))] = {{"pixels", class_pixels[i]},
                                                {"samples", class_samples[i]}};
  j["classes"] = classes;
  j["time_ms"] = time_ms;
  j["time_pass1_ms"] = time_pass1_ms;
  j["time_pass2_ms"] = time_pass2_ms;
  j["time_growth_ms"] = time_growth_ms;
  if (aux_analyzed) {
    j["aux"] = {{"texels", aux.texels},
                {"hits", aux.hits},
                {"lone", aux.lone},
                {"tooth", aux.tooth},
                {"S", aux.s}};
    j["analysis_ms"] = analysis_ms;
    j["analysis_wait_ms"] = analysis_wait_ms;
  }
  if (next_n > 0) j["next_n"] = next_n;
  return j.dump(2);
}

}  // namespace isocast
