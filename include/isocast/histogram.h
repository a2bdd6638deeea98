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
  // Value below which a fraction p (0..1) of the voxels lies, interpolated inside the bin.
  double percentile(double p) const;
};

Histogram compute_histogram(const Volume& volume, int bins = 256);

// Isovalues that separate the main populations of the histogram (Otsu's thresholds over the
// non-background voxels): a starting point for a user who does not know the data.
std::vector<double> suggest_isovalues(const Histogram& h, int count = 2);

}  // namespace isocast
