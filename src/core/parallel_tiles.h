// Runs a function over a 2-D range in square tiles on a few threads; tiles are handed out by an
// atomic counter so threads that finish early take more.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

namespace isocast {

inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

// The side of square tiles, at most `largest`, that cut a width x height range into at least 8
// tiles a thread: fewer leave a thread idle while another finishes a costly tile.
inline int balanced_tile(int width, int height, int threads, int largest) {
  const double side = std::sqrt(double(width) * double(height) / (8.0 * std::max(1, threads)));
  return std::clamp(int(side), 1, largest);
}

// f(x0, y0, x1, y1, thread) for each tile [x0, x1) x [y0, y1).
template <class F>
void parallel_tiles(int width, int height, int tile, int threads, F&& f) {
  const int tx = (width + tile - 1) / tile, ty = (height + tile - 1) / tile;
  std::atomic<int> next{0};
  auto worker = [&](int thread) {
    for (int t; (t = next.fetch_add(1)) < tx * ty;) {
      const int x0 = (t % tx) * tile, y0 = (t / tx) * tile;
      f(x0, y0, std::min(x0 + tile, width), std::min(y0 + tile, height), thread);
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker, i);
  worker(0);
  for (auto& th : pool) th.join();
}

}  // namespace isocast
