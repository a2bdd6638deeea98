#include "core/minmax_pyramid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <type_traits>

#include "core/parallel_tiles.h"
#include "isocast/error.h"

namespace isocast {
namespace {

// Cells along an axis of n voxels: they cover voxel cells 0 .. n-2 (one cell for n = 1).
int cells_along(std::int64_t n, int side) {
  return int(std::max<std::int64_t>(1, (n - 1 + side - 1) / side));
}

// The type a cell's range is kept in: the voxels' own for 8- and 16-bit integers (exact), the
// float the sampler converts every other type to.
template <class T>
using RangeValue = std::conditional_t<
    std::is_integral_v<T> && sizeof(T) <= 2,
    std::conditional_t<std::is_signed_v<T>, std::int16_t, std::uint16_t>, float>;

template <class V>
struct Range {
  V lo = std::numeric_limits<V>::max();
  V hi = std::numeric_limits<V>::lowest();
  void add(V v) {
    if constexpr (std::is_floating_point_v<V>) {
      if (v != v) {  // NaN: any sample near it is unordered; the cell is always active
        lo = -std::numeric_limits<V>::infinity();
        hi = std::numeric_limits<V>::infinity();
        return;
      }
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const Range& r) {
    lo = std::min(lo, r.lo);
    hi = std::max(hi, r.hi);
  }
};

template <class V>
void store(const Range<V>& r, std::uint32_t* w) {
  if constexpr (std::is_floating_point_v<V>) {
    const float lo = r.lo, hi = r.hi;
    std::memcpy(&w[0], &lo, 4);
    std::memcpy(&w[1], &hi, 4);
  } else {
    w[0] = std::uint32_t(std::uint16_t(r.lo)) | (std::uint32_t(std::uint16_t(r.hi)) << 16);
  }
}

template <class V>
Range<V> load(const std::uint32_t* w) {
  Range<V> r;
  if constexpr (std::is_floating_point_v<V>) {
    std::memcpy(&r.lo, &w[0], 4);
    std::memcpy(&r.hi, &w[1], 4);
  } else {
    r.lo = V(std::uint16_t(w[0] & 0xFFFFu));
    r.hi = V(std::uint16_t(w[0] >> 16));
  }
  return r;
}

template <class T>
void build_levels(const Volume& volume, const T* data, MinMaxPyramid& p, int threads) {
  using V = RangeValue<T>;
  const int wpc = p.words_per_cell;
  const std::int64_t nx = volume.dims()[0], ny = volume.dims()[1], nz = volume.dims()[2];
  const int workers =
      threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  // Level 0: the range of each cell's (S+1)^3 voxels, one cell row (cy, cz) per task. The
  // row's (S+1)^2 voxel rows are first folded into one, voxel by voxel along x (a loop the
  // compiler vectorises: the minimum and maximum ignore NaN, which is flagged beside them),
  // then that row into the cells, overlapping by one voxel.
  {
    const int s = p.cells[0];
    const int gx = p.grid[0][0], gy = p.grid[0][1], gz = p.grid[0][2];
    std::uint32_t* out = p.words.data() + p.offsets[0];
    struct Scratch {
      std::vector<V> lo, hi;
      std::vector<unsigned char> nan;
    };
    std::vector<Scratch> scratch(static_cast<std::size_t>(workers));
    parallel_tiles(gy, gz, 1, workers, [&](int cy, int cz, int, int, int thread) {
      Scratch& w = scratch[std::size_t(thread)];
      w.lo.assign(std::size_t(nx), std::numeric_limits<V>::max());
      w.hi.assign(std::size_t(nx), std::numeric_limits<V>::lowest());
      w.nan.assign(std::size_t(nx), 0);
      V* lo = w.lo.data();
      V* hi = w.hi.data();
      unsigned char* nan = w.nan.data();
      const std::int64_t y0 = std::int64_t(cy) * s, z0 = std::int64_t(cz) * s;
      for (std::int64_t z = z0; z <= std::min(z0 + s, nz - 1); ++z)
        for (std::int64_t y = y0; y <= std::min(y0 + s, ny - 1); ++y) {
          const T* r = data + (z * ny + y) * nx;
          for (std::int64_t x = 0; x < nx; ++x) {
            const V v = V(r[x]);
            lo[x] = v < lo[x] ? v : lo[x];
            hi[x] = hi[x] < v ? v : hi[x];
            if constexpr (std::is_floating_point_v<V>) nan[x] |= v != v;
          }
        }
      for (int cx = 0; cx < gx; ++cx) {
        const std::int64_t x0 = std::int64_t(cx) * s, x1 = std::min(x0 + s, nx - 1);
        Range<V> c;
        bool any_nan = false;
        for (std::int64_t x = x0; x <= x1; ++x) {
          c.add(Range<V>{lo[x], hi[x]});
          any_nan = any_nan || nan[x];
        }
        if constexpr (std::is_floating_point_v<V>)
          if (any_nan) c.add(std::numeric_limits<V>::quiet_NaN());  // always active
        store(c, out + ((std::size_t(cz) * gy + cy) * gx + std::size_t(cx)) * wpc);
      }
    });
  }
  // Coarser levels: the ranges of their children.
  for (std::size_t l = 1; l < p.cells.size(); ++l) {
    const int f = p.cells[l] / p.cells[l - 1];
    const int fx = p.grid[l - 1][0], fy = p.grid[l - 1][1], fz = p.grid[l - 1][2];
    const int gx = p.grid[l][0], gy = p.grid[l][1], gz = p.grid[l][2];
    const std::uint32_t* fine = p.words.data() + p.offsets[l - 1];
    std::uint32_t* out = p.words.data() + p.offsets[l];
    parallel_tiles(gy, gz, 1, workers, [&](int cy, int cz, int, int, int) {
      for (int cx = 0; cx < gx; ++cx) {
        Range<V> c;
        for (int z = cz * f; z < std::min((cz + 1) * f, fz); ++z)
          for (int y = cy * f; y < std::min((cy + 1) * f, fy); ++y)
            for (int x = cx * f; x < std::min((cx + 1) * f, fx); ++x)
              c.add(load<V>(fine + ((std::size_t(z) * fy + y) * fx + std::size_t(x)) * wpc));
        store(c, out + ((std::size_t(cz) * gy + cy) * gx + std::size_t(cx)) * wpc);
      }
    });
  }
}

std::string cells_text(const std::vector<int>& cells) {
  std::string t;
  for (int c : cells) {
    if (!t.empty()) t.push_back(',');
    t.append(std::to_string(c));
  }
  return t;
}

}  // namespace

void check_pyramid_cells(const std::vector<int>& cells) {
  const auto bad = [&](const std::string& why) {
    throw InputError("skip cells '" + cells_text(cells) + "': " + why);
  };
  if (cells.empty() || int(cells.size()) > ISOCAST_MAX_LEVELS)
    bad("give 1 to " + std::to_string(ISOCAST_MAX_LEVELS) + " cell sides, finest first");
  for (std::size_t l = 0; l < cells.size(); ++l) {
    const int c = cells[l];
    if (c < 1 || c > ISOCAST_MAX_CELL || (c & (c - 1)) != 0)
      bad("each side must be a power of two in 1.." + std::to_string(ISOCAST_MAX_CELL));
    if (l > 0 && c <= cells[l - 1]) bad("each side must be larger than the one before");
  }
}

MinMaxPyramid build_minmax_pyramid(const Volume& volume, const std::vector<int>& cells,
                                   int threads) {
  check_pyramid_cells(cells);
  const auto t0 = std::chrono::steady_clock::now();
  MinMaxPyramid p;
  p.cells = cells;
  const ScalarType t = volume.type();
  const bool narrow = scalar_size(t) <= 2 && t != ScalarType::Float32;
  p.format = !narrow ? ISOCAST_RANGE_F32
                     : (t == ScalarType::Int8 || t == ScalarType::Int16 ? ISOCAST_RANGE_I16
                                                                        : ISOCAST_RANGE_U16);
  p.words_per_cell = narrow ? 1 : 2;
  std::size_t words = 0;
  for (int c : cells) {
    const std::array<int, 3> g{cells_along(volume.dims()[0], c), cells_along(volume.dims()[1], c),
                               cells_along(volume.dims()[2], c)};
    p.grid.push_back(g);
    p.offsets.push_back(std::uint32_t(words));
    words += std::size_t(g[0]) * g[1] * g[2] * p.words_per_cell;
  }
  if (words > std::numeric_limits<std::uint32_t>::max())
    throw InputError(volume.source + ": the min-max pyramid of cells " + cells_text(cells) +
                     " needs more than 2^32 words; use coarser cells");
  p.words.resize(words);
  visit_scalar(volume, [&](const auto* data) { build_levels(volume, data, p, threads); });
  p.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

std::shared_ptr<const MinMaxPyramid> cached_minmax_pyramid(const Volume& volume,
                                                          const std::vector<int>& cells,
                                                          int threads, bool* built) {
  bool made = false;
  auto p = volume.cache().get<MinMaxPyramid>("minmax:" + cells_text(cells), [&] {
    made = true;
    return build_minmax_pyramid(volume, cells, threads);
  });
  if (built) *built = made;
  return p;
}

void set_skip_params(shader::FrameParams& params, const MinMaxPyramid& p,
                     const RenderSettings& settings) {
  params.skip = {int(p.cells.size()), p.format, p.words_per_cell,
                 (settings.skip == SkipMode::MinMax ? ISOCAST_SKIP_MARCHES : 0) |
                     (settings.skip_voxels ? ISOCAST_SKIP_VOXELS : 0)};
  for (int l = 0; l < ISOCAST_MAX_LEVELS; ++l) {
    if (l < int(p.cells.size()))
      params.skip_grid[l] = {p.grid[l][0], p.grid[l][1], p.grid[l][2], p.cells[l]};
    else
      params.skip_grid[l] = shader::ivec4(0);
    params.skip_offset[l] = l < int(p.offsets.size()) ? int(p.offsets[l]) : 0;
  }
}

}  // namespace isocast
