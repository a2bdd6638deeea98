// Value histograms, exact percentiles (radix selection over keys ordered as the values), and
// isovalue suggestions by multi-level Otsu thresholding (N. Otsu, "A threshold selection method
// from gray-level histograms", IEEE SMC 1979), searched exactly by dynamic programming over the
// bins.
#include "isocast/histogram.h"

#include <algorithm>
#include <cstring>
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

// std::bit_cast, which the web build's libc++ (13) lacks.
template <class To, class From>
To bits_as(From v) {
  static_assert(sizeof(To) == sizeof(From));
  To to;
  std::memcpy(&to, &v, sizeof to);
  return to;
}

// An unsigned key per value whose order is the values' order: two's-complement integers with
// the sign bit flipped; IEEE floats with all bits flipped when negative, else the sign bit set.
template <class T>
auto order_key(T v) {
  using Key = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  constexpr Key sign = Key(Key(1) << (8 * sizeof(T) - 1));
  if constexpr (std::is_floating_point_v<T>) {
    const Key bits = bits_as<Key>(v);
    return Key(bits & sign ? ~bits : bits | sign);
  } else {
    return Key(Key(v) ^ (std::is_signed_v<T> ? sign : Key(0)));
  }
}

template <class T, class Key>
T from_order_key(Key key) {
  constexpr Key sign = Key(Key(1) << (8 * sizeof(T) - 1));
  if constexpr (std::is_floating_point_v<T>)
    return bits_as<T>(Key(key & sign ? key ^ sign : ~key));
  else
    return T(Key(key ^ (std::is_signed_v<T> ? sign : Key(0))));
}

template <class T>
bool is_finite(T v) {
  if constexpr (std::is_floating_point_v<T>) return std::isfinite(v);
  (void)v;
  return true;
}

// The bin that holds the 0-based rank (below the sum of the counts), and the rank inside it.
std::pair<std::size_t, std::uint64_t> find_rank(const std::uint64_t* counts, std::uint64_t rank) {
  std::size_t bin = 0;
  while (counts[bin] <= rank) rank -= counts[bin++];
  return {bin, rank};
}

// Radix selection over the order keys, 16 bits a pass (8 for bytes): the first pass counts
// the top digit of every finite value's key, which fixes the digit of each wanted rank; each
// further pass counts the next digit among the values that share a wanted rank's known digits.
// So 8- and 16-bit data takes one counting pass, 32-bit two and 64-bit four, with no copy of the
// volume, and the last pass gives whole keys, i.e. voxel values.
template <class T>
std::vector<double> radix_percentiles(const T* p, std::size_t n,
                                      const std::vector<double>& percents) {
  using Key = decltype(order_key(T()));
  constexpr int kBits = 8 * sizeof(T), kDigit = kBits < 16 ? kBits : 16;
  constexpr std::size_t kBins = std::size_t(1) << kDigit;

  std::vector<std::uint64_t> counts(kBins, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (is_finite(p[i])) ++counts[std::size_t(order_key(p[i]) >> (kBits - kDigit))];
  const std::uint64_t total = std::accumulate(counts.begin(), counts.end(), std::uint64_t(0));
  if (total == 0) return {};

  // Per wanted rank, the key's digits known so far (high bits first) and the rank among the
  // values whose keys start with them. Nearest rank: max(1, ceil(p/100 * N)), 1-based; p * N
  // is exact for integer percents, so ceil lands on the right rank.
  struct Wanted {
    Key prefix;
    std::uint64_t rank;
  };
  std::vector<Wanted> wanted;
  for (double pc : percents) {
    const auto rank = std::uint64_t(std::max(std::ceil(pc * double(total) / 100), 1.0)) - 1;
    const auto [digit, inside] = find_rank(counts.data(), rank);
    wanted.push_back({Key(digit), inside});
  }

  for (int known = kDigit; known < kBits; known += kDigit) {
    const int shift = kBits - known - kDigit;  // this pass counts key bits [shift, shift + 16)
    std::vector<Key> prefixes;
    for (const Wanted& w : wanted) prefixes.push_back(w.prefix);
    std::sort(prefixes.begin(), prefixes.end());
    prefixes.erase(std::unique(prefixes.begin(), prefixes.end()), prefixes.end());
    // The prefixes by their top digit, so that most values are dismissed by one lookup:
    // prefixes[first[d] .. first[d + 1]) start with digit d.
    std::vector<std::uint32_t> first(kBins + 1, 0);
    for (Key prefix : prefixes) ++first[std::size_t(prefix >> (known - kDigit)) + 1];
    std::partial_sum(first.begin(), first.end(), first.begin());
    counts.assign(prefixes.size() * kBins, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_finite(p[i])) continue;
      const Key key = order_key(p[i]);
      const std::size_t top = std::size_t(key >> (kBits - kDigit));
      for (std::uint32_t j = first[top]; j < first[top + 1]; ++j) {
        if (prefixes[j] != Key(key >> (shift + kDigit))) continue;
        ++counts[j * kBins + std::size_t((key >> shift) & (kBins - 1))];
        break;
      }
    }
    for (Wanted& w : wanted) {
      const auto group = std::lower_bound(prefixes.begin(), prefixes.end(), w.prefix);
      const auto [digit, inside] =
          find_rank(counts.data() + std::size_t(group - prefixes.begin()) * kBins, w.rank);
      w = {Key(Key(w.prefix << kDigit) | Key(digit)), inside};
    }
  }
  std::vector<double> out;
  for (const Wanted& w : wanted) out.push_back(double(from_order_key<T>(w.prefix)));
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
  return visit_scalar(
      volume, [&](const auto* p) { return radix_percentiles(p, volume.voxel_count(), percents); });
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
