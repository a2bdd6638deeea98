#include "isocast/fidelity.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "isocast/error.h"

namespace isocast {

Fidelity compare_frames(const Frame& test, const Frame& ref, double step) {
  if (test.color.width != ref.color.width || test.color.height != ref.color.height)
    throw InputError("cannot compare frames of different sizes");
  Fidelity f;
  f.pixels = ref.color.pixels.size();
  double depth_sum = 0, color_sum = 0, sq_sum = 0;
  std::uint64_t depth_count = 0;
  for (std::size_t p = 0; p < f.pixels; ++p) {
    const bool ht = test.layer.pixels[p] != kMissLayer, hr = ref.layer.pixels[p] != kMissLayer;
    bool wrong = false;
    if (ht != hr) {
      ++f.hit_miss_mismatch;
      wrong = true;
    } else if (ht && test.layer.pixels[p] != ref.layer.pixels[p]) {
      ++f.layer_mismatch;
      wrong = true;
    } else if (ht) {
      const double e = std::abs(double(test.depth.pixels[p]) - ref.depth.pixels[p]) / step;
      f.max_depth_error_steps = std::max(f.max_depth_error_steps, e);
      depth_sum += e;
      ++depth_count;
      if (e > 1) ++f.depth_mismatch, wrong = true;
    }
    const Rgba8 a = test.color.pixels[p], b = ref.color.pixels[p];
    const int d[3] = {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)};
    int dmax = 0;
    for (int c : d) {
      dmax = std::max(dmax, c);
      color_sum += c;
      sq_sum += double(c) * c;
    }
    f.max_color_error = std::max(f.max_color_error, double(dmax));
    f.pixels_over_2 += dmax > 2;
    f.wrong_pixels += wrong || dmax > 2;
  }
  const double channels = 3.0 * double(std::max<std::uint64_t>(f.pixels, 1));
  f.mean_depth_error_steps = depth_count ? depth_sum / depth_count : 0;
  f.mean_color_error = color_sum / channels;
  const double mse = sq_sum / channels;
  f.psnr_db =
      mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  f.share_over_2 = f.pixels ? double(f.pixels_over_2) / f.pixels : 0;
  f.wrong_share = f.pixels ? double(f.wrong_pixels) / f.pixels : 0;
  return f;
}

Speedup speedup_over(const Frame& test, const Frame& baseline) {
  Speedup s;
  s.baseline_reads = baseline.stats.voxel_reads();
  // Both frames without the min-max pyramid's build, as the bench times them: the build is once
  // per volume, and the baselines, rendered after the frame, find it built.
  s.baseline_time_ms = baseline.stats.time_ms - baseline.stats.skip_build_ms;
  const double test_ms = test.stats.time_ms - test.stats.skip_build_ms;
  const std::uint64_t reads = test.stats.voxel_reads();
  s.reads = reads ? double(s.baseline_reads) / double(reads) : 0.0;
  s.time = test_ms > 0 ? s.baseline_time_ms / test_ms : 0.0;
  return s;
}

Comparison compare_with_baseline(const Frame& test, const Frame& plain, const Frame* skipping) {
  Comparison c;
  c.fidelity = compare_frames(test, plain, plain.stats.step);
  c.plain = speedup_over(test, plain);
  if (skipping) c.skipping = speedup_over(test, *skipping);
  return c;
}

Comparison compare_with_baselines(Renderer& renderer, const Volume& volume, const Camera& camera,
                                  const RenderSettings& settings, const Frame& frame,
                                  Frame* plain_out) {
  RenderSettings base = settings;
  base.method = Method::Baseline;
  base.analyze_aux = false;
  base.skip = SkipMode::None;
  Frame plain = renderer.render(volume, camera, base);
  Comparison c;
  if (settings.skip == SkipMode::MinMax) {
    base.skip = SkipMode::MinMax;
    const Frame skipping = renderer.render(volume, camera, base);
    c = compare_with_baseline(frame, plain, &skipping);
  } else {
    c = compare_with_baseline(frame, plain);
  }
  if (plain_out) *plain_out = std::move(plain);
  return c;
}

RenderSettings exact_reference_settings(const RenderSettings& settings) {
  RenderSettings exact = settings;
  exact.intersect = Intersect::Exact;
  exact.method = Method::Baseline;
  exact.skip = SkipMode::MinMax;
  exact.analyze_aux = false;
  exact.part.reset();
  return exact;
}

Fidelity compare_with_exact(Renderer& renderer, const Volume& volume, const Camera& camera,
                            const RenderSettings& settings, const Frame& frame,
                            Frame* exact_out) {
  Frame reference = renderer.render(volume, camera, exact_reference_settings(settings));
  const Fidelity f = compare_frames(frame, reference, frame.stats.step);
  if (exact_out) *exact_out = std::move(reference);
  return f;
}

Image<Rgba8> difference_image(const Frame& test, const Frame& ref, float gain) {
  Image<Rgba8> out(ref.color.width, ref.color.height, Rgba8{0, 0, 0, 255});
  for (std::size_t p = 0; p < out.pixels.size(); ++p) {
    const bool ht = test.layer.pixels[p] != kMissLayer, hr = ref.layer.pixels[p] != kMissLayer;
    if (ht != hr) {
      out.pixels[p] = {255, 0, 255, 255};
    } else if (test.layer.pixels[p] != ref.layer.pixels[p]) {
      out.pixels[p] = {255, 255, 0, 255};
    } else if (ht && std::abs(double(test.depth.pixels[p]) - ref.depth.pixels[p]) > ref.stats.step) {
      out.pixels[p] = {0, 255, 255, 255};  // the same surface, too deep (or too near)
    } else {
      const Rgba8 a = test.color.pixels[p], b = ref.color.pixels[p];
      auto amp = [&](int x, int y) {
        return std::uint8_t(std::min(255.0f, std::abs(x - y) * gain));
      };
      out.pixels[p] = {amp(a.r, b.r), amp(a.g, b.g), amp(a.b, b.b), 255};
    }
  }
  return out;
}

Image<Rgba8> class_image(const Frame& frame) {
  Image<Rgba8> out = frame.color;
  for (std::size_t p = 0; p < out.pixels.size(); ++p) {
    switch (PixelClass(frame.pixel_class.pixels[p])) {
      case PixelClass::Culled:
        out.pixels[p] = {40, 60, 230, 255};
        break;
      case PixelClass::Outline:
        out.pixels[p] = {230, 30, 30, 255};
        break;
      case PixelClass::LayerChange:
        out.pixels[p] = {255, 255, 255, 255};
        break;
      default:
        break;
    }
  }
  return out;
}

Image<Rgba8> aux_image(const Frame& frame) {
  const Image<float>& d = frame.aux_depth;
  Image<Rgba8> out(d.width, d.height, Rgba8{0, 0, 0, 255});
  float lo = std::numeric_limits<float>::max(), hi = 0;
  for (float v : d.pixels)
    if (v != kMissDepth) lo = std::min(lo, v), hi = std::max(hi, v);
  static const Rgba8 tint[4] = {{255, 255, 255}, {255, 200, 120}, {140, 200, 255}, {170, 255, 150}};
  for (std::size_t p = 0; p < d.pixels.size(); ++p) {
    if (frame.aux_layer.pixels[p] == kMissLayer) continue;
    const float near = hi > lo ? 1 - (d.pixels[p] - lo) / (hi - lo) : 1;
    const Rgba8 t = tint[frame.aux_layer.pixels[p] % 4];
    const float b = 0.25f + 0.75f * near;
    out.pixels[p] = {std::uint8_t(t.r * b), std::uint8_t(t.g * b), std::uint8_t(t.b * b), 255};
  }
  return out;
}

}  // namespace isocast
