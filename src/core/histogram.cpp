// Value histograms, percentiles, and isovalue suggestions by multi-level Otsu thresholding
// (N. Otsu, "A threshold selection method from gray-level histograms", IEEE SMC 1979), searched
// exactly by dynamic programming over the bins.
#include "isocast/histogram.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace isocast {

Histogram compute_histogram(const Volume& volume, int bins) {
  Histogram h;
  h.counts.assign(std::size_t(std::max(bins, 1)), 0);
  if (volume.empty()) return h;
  const std::size_t n = volume.voxel_count();
  visit_scalar(volume, [&](const auto* p) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
    if constexpr (std::is_floating_point_v<T>) {
      // NaN and infinities carry no level to show or pick; the range is over finite values.
      h.min = std::numeric_limits<double>::infinity();
      h.max = -h.min;
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(p[i])) continue;
        h.min = std::min(h.min, double(p[i]));
        h.max = std::max(h.max, double(p[i]));
      }
      if (h.min > h.max) h.min = h.max = 0;
    } else {
      const ValueRange r = volume.range();
      h.min = r.min;
      h.max = r.max;
    }
    const double scale = h.max > h.min ? double(h.counts.size()) / (h.max - h.min) : 0.0;
    const std::size_t last = h.counts.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = double(p[i]);
      if constexpr (std::is_floating_point_v<T>)
        if (!std::isfinite(v)) continue;
      ++h.counts[std::min(std::size_t((v - h.min) * scale), last)];
      ++h.total;
    }
  });
  return h;
}

double Histogram::percentile(double p) const {
  if (total == 0 || counts.empty()) return min;
  const double target = std::clamp(p, 0.0, 1.0) * double(total);
  double below = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double c = double(counts[i]);
    if (c > 0 && below + c >= target) return min + (double(i) + (target - below) / c) * bin_width();
    below += c;
  }
  return max;
}

// Thresholds maximise the between-class variance of count+1 classes, i.e. the sum over classes
// of (sum of values)^2 / (voxel count). Background is not dropped but capped: when the lowest bin
// (CT air, MRI zero background) outweighs every other bin, it counts only as much as the tallest
// of them, so it still forms a class (its threshold is the skin surface) without swamping the
// variance that separates the tissues. Empty bins are skipped, and each threshold lies halfway
// across the gap between the two classes it separates.
std::vector<double> suggest_isovalues(const Histogram& h, int count) {
  std::vector<std::size_t> bins;  // non-empty bins
  for (std::size_t i = 0; i < h.counts.size(); ++i)
    if (h.counts[i] > 0) bins.push_back(i);
  const std::size_t n = bins.size();
  if (count <= 0 || n < 2) return {};
  const std::size_t classes = std::min(std::size_t(count) + 1, n);

  double tallest_other = 0;
  for (std::size_t b = 1; b < n; ++b)
    tallest_other = std::max(tallest_other, double(h.counts[bins[b]]));
  std::vector<double> w(n + 1, 0), s(n + 1, 0);  // prefix sums of weight and weight * value
  for (std::size_t b = 0; b < n; ++b) {
    double c = double(h.counts[bins[b]]);
    if (b == 0) c = std::min(c, tallest_other);
    w[b + 1] = w[b] + c;
    s[b + 1] = s[b] + c * h.bin_center(bins[b]);
  }
  const auto score = [&](std::size_t a, std::size_t b) {  // one class of bins [a, b)
    const double cw = w[b] - w[a], cs = s[b] - s[a];
    return cw > 0 ? cs * cs / cw : 0.0;
  };

  // best[c][j]: top score splitting the first j bins into c+1 classes; cut[c][j]: where the last
  // of them starts.
  const double none = -std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> best(classes, std::vector<double>(n + 1, none));
  std::vector<std::vector<std::size_t>> cut(classes, std::vector<std::size_t>(n + 1, 0));
  for (std::size_t j = 1; j <= n; ++j) best[0][j] = score(0, j);
  for (std::size_t c = 1; c < classes; ++c)
    for (std::size_t j = c + 1; j <= n; ++j)
      for (std::size_t i = c; i < j; ++i) {
        const double v = best[c - 1][i] + score(i, j);
        if (v > best[c][j]) {
          best[c][j] = v;
          cut[c][j] = i;
        }
      }

  std::vector<double> thresholds(classes - 1);
  std::size_t j = n;
  for (std::size_t c = classes - 1; c > 0; --c) {
    const std::size_t i = cut[c][j];  // class c starts at bins[i]
    const double upper_edge_below = h.min + double(bins[i - 1] + 1) * h.bin_width();
    const double lower_edge_above = h.min + double(bins[i]) * h.bin_width();
    thresholds[c - 1] = 0.5 * (upper_edge_below + lower_edge_above);
    j = i;
  }
  return thresholds;
}

}  // namespace isocast
