// Value histograms, exact percentiles (a counting pass, or a histogram pass then selection
// inside the bins that hold the ranks), and isovalue suggestions by multi-level Otsu
// thresholding (N. Otsu, "A threshold selection method from gray-level histograms", IEEE SMC
// 1979), searched exactly by dynamic programming over the bins.
#include "isocast/histogram.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>

#include "isocast/error.h"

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

namespace {

// Integer data whose values span at most this many levels is counted one level per bin, which
// is exact in one pass; wider data is binned this finely before selecting inside the bins.
constexpr std::size_t kCountedLevels = std::size_t(1) << 16;

// 0-based ranks of the nearest-rank percentiles among n values: rank max(1, ceil(p/100 * n)) - 1.
// p * n is exact for the integer percents the CLI asks, so ceil lands on the right rank.
std::vector<std::uint64_t> nearest_ranks(const std::vector<double>& percents, std::uint64_t n) {
  std::vector<std::uint64_t> ranks;
  for (double p : percents)
    ranks.push_back(std::uint64_t(std::max(std::ceil(p * double(n) / 100), 1.0)) - 1);
  return ranks;
}

struct BinRank {
  std::size_t bin;      // the bin that holds the rank
  std::uint64_t index;  // the rank among that bin's values
};

// Where each rank (each below the sum of the counts) falls, in one walk over the counts.
std::vector<BinRank> locate(const std::vector<std::uint64_t>& counts,
                            const std::vector<std::uint64_t>& ranks) {
  std::vector<std::size_t> order(ranks.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return ranks[a] < ranks[b]; });
  std::vector<BinRank> where(ranks.size());
  std::size_t bin = 0;
  std::uint64_t below = 0;
  for (std::size_t i : order) {
    while (below + counts[bin] <= ranks[i]) below += counts[bin++];
    where[i] = {bin, ranks[i] - below};
  }
  return where;
}

// Integers counted one level per bin: level v goes to bin v - lo, for lo <= v < lo + levels.
template <class T>
std::vector<double> counted_percentiles(const T* p, std::size_t n, std::int64_t lo,
                                        std::size_t levels, const std::vector<double>& percents) {
  std::vector<std::uint64_t> counts(levels, 0);
  for (std::size_t i = 0; i < n; ++i) ++counts[std::size_t(std::int64_t(p[i]) - lo)];
  std::vector<double> out;
  for (const BinRank& r : locate(counts, nearest_ranks(percents, n)))
    out.push_back(double(lo + std::int64_t(r.bin)));
  return out;
}

template <class T>
bool is_finite(T v) {
  if constexpr (std::is_floating_point_v<T>) return std::isfinite(v);
  (void)v;
  return true;
}

// The least and greatest finite value; the first is greater when there is none.
template <class T>
std::pair<T, T> finite_range(const T* p, std::size_t n) {
  T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
  for (std::size_t i = 0; i < n; ++i) {
    const T v = p[i];
    if (!is_finite(v)) continue;
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
  }
  return {lo, hi};
}

// Wide integers and floats: a pass counts the finite values in kCountedLevels equal bins over
// their range, noting each bin's least and greatest value; a rank in a bin of one value (a
// padding value, integer-valued floats) is that value. A second pass goes over the other bins
// that hold ranks: it counts their values equal to the bin's least or greatest (background and
// saturated voxels, which can be most of a bin) and keeps the ones between, where nth_element
// picks the rank. The bin of a value is a monotone function of it (every step rounds
// monotonically), so a bin's values are exactly the ranks its count says; memory is the size
// of those values, not of the volume.
template <class T>
std::vector<double> selected_percentiles(const T* p, std::size_t n,
                                         const std::vector<double>& percents) {
  const auto [lo, hi] = finite_range(p, n);
  if (lo > hi) return {};  // no finite value
  if (lo == hi) return std::vector<double>(percents.size(), double(lo));

  // Halves, so that hi - lo cannot overflow to infinity for doubles near the limits.
  const double base = double(lo) / 2;
  const double scale = double(kCountedLevels) / (double(hi) / 2 - base);
  const auto bin_of = [&](T v) {
    return std::min(std::size_t((double(v) / 2 - base) * scale), kCountedLevels - 1);
  };
  std::vector<std::uint64_t> counts(kCountedLevels, 0);
  std::vector<T> least(kCountedLevels, hi), greatest(kCountedLevels, lo);
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const T v = p[i];
    if (!is_finite(v)) continue;
    const std::size_t b = bin_of(v);
    ++counts[b];
    ++total;
    least[b] = v < least[b] ? v : least[b];
    greatest[b] = v > greatest[b] ? v : greatest[b];
  }

  struct Gathered {
    std::uint64_t at_least = 0, at_greatest = 0;
    std::vector<T> between;
  };
  const std::vector<BinRank> where = locate(counts, nearest_ranks(percents, total));
  std::vector<int> slot(kCountedLevels, -1);  // bin -> its entry in `gathered`
  std::vector<Gathered> gathered;
  for (const BinRank& r : where) {
    if (least[r.bin] == greatest[r.bin] || slot[r.bin] >= 0) continue;
    slot[r.bin] = int(gathered.size());
    gathered.emplace_back();
  }
  if (!gathered.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_finite(p[i])) continue;
      const std::size_t b = bin_of(p[i]);
      if (slot[b] < 0) continue;
      Gathered& g = gathered[std::size_t(slot[b])];
      if (p[i] == least[b])
        ++g.at_least;
      else if (p[i] == greatest[b])
        ++g.at_greatest;
      else
        g.between.push_back(p[i]);
    }
  }
  std::vector<double> out;
  for (const BinRank& r : where) {
    T value = least[r.bin];
    if (slot[r.bin] >= 0) {
      Gathered& g = gathered[std::size_t(slot[r.bin])];
      if (r.index >= counts[r.bin] - g.at_greatest) {
        value = greatest[r.bin];
      } else if (r.index >= g.at_least) {
        const auto nth = g.between.begin() + std::ptrdiff_t(r.index - g.at_least);
        std::nth_element(g.between.begin(), nth, g.between.end());
        value = *nth;
      }
    }
    out.push_back(double(value));
  }
  return out;
}

}  // namespace

std::vector<double> exact_percentiles(const Volume& volume, const std::vector<double>& percents) {
  for (double p : percents) {
    if (p >= 0 && p <= 100) continue;
    char buf[64];
    std::snprintf(buf, sizeof buf, "percentile %g: expected a percent in 0..100", p);
    throw InputError(buf);
  }
  if (volume.empty() || volume.voxel_count() == 0) return {};
  const std::size_t n = volume.voxel_count();
  return visit_scalar(volume, [&](const auto* p) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
    if constexpr (std::is_integral_v<T> && sizeof(T) <= 2) {
      return counted_percentiles(p, n, std::int64_t(std::numeric_limits<T>::lowest()),
                                 std::size_t(1) << (8 * sizeof(T)), percents);
    } else {
      if constexpr (std::is_integral_v<T>) {
        const ValueRange r = volume.range();
        if (r.max - r.min < double(kCountedLevels))
          return counted_percentiles(p, n, std::int64_t(r.min), std::size_t(r.max - r.min) + 1,
                                     percents);
      }
      return selected_percentiles(p, n, percents);
    }
  });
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
