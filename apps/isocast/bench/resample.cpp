#include "resample.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <type_traits>
#include <vector>

#include "isocast/error.h"

namespace isocast::bench {

Volume resample_cube(const Volume& in, int n, int threads) {
  if (n < 2) throw InputError("resample: N must be at least 2");
  Volume out = Volume::allocate({n, n, n}, in.type(), in.source + " resampled");
  const Dims d = in.dims();
  Geometry g = in.geometry();
  double scale[3];
  for (int a = 0; a < 3; ++a) {
    scale[a] = double(d[a] - 1) / (n - 1);
    g.spacing[a] = d[a] > 1 ? in.geometry().spacing[a] * scale[a] : in.geometry().spacing[a];
  }
  out.set_geometry(g);
  out.source = in.source + "@" + std::to_string(n) + "^3";
  const int workers = threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()));
  visit_scalar(in, [&](const auto* src) {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(src)>>;
    T* dst = out.as<T>();
    auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
      return double(src[(k * d[1] + j) * d[0] + i]);
    };
    auto slab = [&](int k0, int k1) {
      for (int k = k0; k < k1; ++k) {
        const double z = k * scale[2];
        const std::int64_t z0 = std::min<std::int64_t>(std::int64_t(z), d[2] - 1),
                           z1 = std::min<std::int64_t>(z0 + 1, d[2] - 1);
        const double fz = z - z0;
        for (int j = 0; j < n; ++j) {
          const double y = j * scale[1];
          const std::int64_t y0 = std::min<std::int64_t>(std::int64_t(y), d[1] - 1),
                             y1 = std::min<std::int64_t>(y0 + 1, d[1] - 1);
          const double fy = y - y0;
          for (int i = 0; i < n; ++i) {
            const double x = i * scale[0];
            const std::int64_t x0 = std::min<std::int64_t>(std::int64_t(x), d[0] - 1),
                               x1 = std::min<std::int64_t>(x0 + 1, d[0] - 1);
            const double fx = x - x0;
            auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
            const double v = lerp(lerp(lerp(at(x0, y0, z0), at(x1, y0, z0), fx),
                                       lerp(at(x0, y1, z0), at(x1, y1, z0), fx), fy),
                                  lerp(lerp(at(x0, y0, z1), at(x1, y0, z1), fx),
                                       lerp(at(x0, y1, z1), at(x1, y1, z1), fx), fy),
                                  fz);
            dst[(std::int64_t(k) * n + j) * n + i] =
                std::is_integral_v<T> ? T(std::lround(v)) : T(v);
          }
        }
      }
    };
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w)
      pool.emplace_back(slab, n * w / workers, n * (w + 1) / workers);
    for (auto& t : pool) t.join();
  });
  return out;
}

}  // namespace isocast::bench
