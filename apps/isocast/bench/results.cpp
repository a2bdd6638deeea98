#include "results.h"

#include <algorithm>

namespace isocast::bench {

Timing make_timing(std::vector<double> ms) {
  Timing t;
  t.ms = ms;
  if (ms.empty()) return t;
  std::sort(ms.begin(), ms.end());
  t.min_ms = ms.front();
  const std::size_t h = ms.size() / 2;
  t.median_ms = ms.size() % 2 ? ms[h] : 0.5 * (ms[h - 1] + ms[h]);
  return t;
}

}  // namespace isocast::bench
