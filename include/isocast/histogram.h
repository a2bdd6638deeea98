// Value histograms, percentiles and suggested isovalues, for `isocast info` and the viewer.
#pragma once

#include <cstdint>
#include <vector>

#include "isocast/volume.h"

namespace isocast {

struct Histogram {
  double min = 0, max = 0;            // value range covered by the bins
  std::vector<std::uint64_t> counts;  // equal-width bins over [min, max]
  std::uint64_t total = 0;

  double bin_width() const { return counts.empty() ? 0 : (max - min) / counts.size(); }
  double bin_center(std::size_t i) const { return min + (i + 0.5) * bin_width(); }
  // Value below which a fraction p (0..1) of the voxels lies, interpolated inside the bin: an
  // estimate from the counts alone (the viewer's starting isovalue); exact_percentiles is exact.
  double percentile(double p) const;
};

Histogram compute_histogram(const Volume& volume, int bins = 256);

// Exact order statistics of the finite voxel values, one per entry of `percents` (each in
// 0..100, any order). p% is the nearest-rank percentile: among the N finite values sorted
// ascending, the one of rank max(1, ceil(p / 100 * N)), i.e. the smallest voxel value with at
// least p% of the values at or below it. So 0% is the minimum, 100% the maximum, and every
// result is a voxel value (an integer for integer data). NaN and infinities are left out, as in
// compute_histogram. Returns an empty vector when the volume holds no finite value; throws
// InputError naming the percent when one is outside 0..100.
std::vector<double> exact_percentiles(const Volume& volume, const std::vector<double>& percents);

// Isovalues that separate the main populations of the histogram (Otsu's thresholds over the
// non-background voxels): a starting point for a user who does not know the data.
std::vector<double> suggest_isovalues(const Histogram& h, int count = 2);

}  // namespace isocast
