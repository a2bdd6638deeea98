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

// The type level 0 folds voxels in: the voxels' own for 8- and 16-bit integers (converting
// them to RangeValue is exact and monotone, so it commutes with the minimum and maximum), else
// RangeValue, the float every voxel is converted to as it is read.
template <class T>
using FoldValue = std::conditional_t<std::is_integral_v<T> && sizeof(T) <= 2, T, float>;

// lo[x], hi[x] and nan[x] take in voxel x of R rows.
template <int R, class T, class A>
[[gnu::always_inline]] inline void fold_rows_body(A* __restrict lo, A* __restrict hi,
                                                  std::int32_t* __restrict nan, std::size_t n,
                                                  const T* const (&rows)[R]) {
  for (std::size_t x = 0; x < n; ++x) {
    A v[R];
    for (int r = 0; r < R; ++r) v[r] = A(rows[r][x]);
    A u = lo[x], w = hi[x];
    for (int r = 0; r < R; ++r) {
      u = v[r] < u ? v[r] : u;
      w = w < v[r] ? v[r] : w;
    }
    lo[x] = u;
    hi[x] = w;
    if constexpr (std::is_floating_point_v<A>) {
      std::int32_t q = nan[x];
      // isunordered(a, b): a or b is NaN, one instruction for two voxels
      for (int r = 0; r + 1 < R; r += 2) q |= -std::int32_t(std::isunordered(v[r], v[r + 1]));
      if constexpr (R % 2 == 1) q |= -std::int32_t(v[R - 1] != v[R - 1]);
      nan[x] = q;
    }
  }
}

// The same with 32-byte vectors where the processor has them (the same instructions, twice as
// wide: the same ranges, bit for bit): 5-10% off a 512^3 float build on one thread.
#if defined(__x86_64__) && defined(__GNUC__)
template <int R, class T, class A>
[[gnu::target("avx2")]] void fold_rows_avx2(A* lo, A* hi, std::int32_t* nan, std::size_t n,
                                            const T* const (&rows)[R]) {
  fold_rows_body<R>(lo, hi, nan, n, rows);
}
#endif

template <int R, class T, class A>
void fold_rows(A* lo, A* hi, std::int32_t* nan, std::size_t n, const T* const (&rows)[R]) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = __builtin_cpu_supports("avx2");  // asked once, after start-up
  if (avx2) return fold_rows_avx2<R>(lo, hi, nan, n, rows);
#endif
  fold_rows_body<R>(lo, hi, nan, n, rows);
}

// lo[x], hi[x] and nan[x] take in those of another line (restrict parameters: for 8-bit lines
// the compiler would otherwise assume they alias and leave the loop scalar).
template <class A>
void merge_lines(A* __restrict lo, A* __restrict hi, std::int32_t* __restrict nan,
                 const A* __restrict lo2, const A* __restrict hi2,
                 const std::int32_t* __restrict nan2, std::size_t n) {
  for (std::size_t x = 0; x < n; ++x) {
    lo[x] = lo2[x] < lo[x] ? lo2[x] : lo[x];
    hi[x] = hi[x] < hi2[x] ? hi2[x] : hi[x];
  }
  if constexpr (std::is_floating_point_v<A>)
    for (std::size_t x = 0; x < n; ++x) nan[x] |= nan2[x];
}

// The ranges of a line's cells: cell c takes in values c s .. c s + s (the last ones clipped to
// the line's n).
template <class A>
void line_cells(const A* __restrict lo, const A* __restrict hi, const std::int32_t* __restrict nan,
                std::size_t n, int s, A* __restrict clo, A* __restrict chi,
                std::int32_t* __restrict cnan, std::size_t cells) {
  for (std::size_t c = 0; c < cells; ++c) {
    const std::size_t x0 = c * std::size_t(s), x1 = std::min(x0 + std::size_t(s), n - 1);
    A u = lo[x0], w = hi[x0];
    std::int32_t q = 0;
    for (std::size_t x = x0; x <= x1; ++x) {
      u = lo[x] < u ? lo[x] : u;
      w = w < hi[x] ? hi[x] : w;
      if constexpr (std::is_floating_point_v<A>) q |= nan[x];
    }
    clo[c] = u;
    chi[c] = w;
    if constexpr (std::is_floating_point_v<A>) cnan[c] = q;
  }
}

// The running ranges of lines of voxel columns along x: lo[x], hi[x] and, for floats, nan[x]
// (all ones once a NaN was seen: the minimum and maximum skip NaN, which lets the compiler
// vectorise each as one instruction). Ties keep the value folded first, as the voxel-by-voxel
// fold in z, y, x order does (-0 and +0 stay apart, bit for bit).
template <class A>
struct Lines {
  std::vector<A> lo, hi;
  std::vector<std::int32_t> nan;
  std::size_t n = 0;  // voxels a line

  void resize(std::size_t lines, std::size_t nx) {
    n = nx;
    lo.resize(lines * nx);
    hi.resize(lines * nx);
    if constexpr (std::is_floating_point_v<A>) nan.resize(lines * nx);
  }
  void reset(std::size_t l) {
    std::fill_n(lo.data() + l * n, n, std::numeric_limits<A>::max());
    std::fill_n(hi.data() + l * n, n, std::numeric_limits<A>::lowest());
    if constexpr (std::is_floating_point_v<A>) std::fill_n(nan.data() + l * n, n, 0);
  }
  void copy(std::size_t from, std::size_t to) {
    std::copy_n(lo.data() + from * n, n, lo.data() + to * n);
    std::copy_n(hi.data() + from * n, n, hi.data() + to * n);
    if constexpr (std::is_floating_point_v<A>)
      std::copy_n(nan.data() + from * n, n, nan.data() + to * n);
  }
  // Line l takes in R rows of voxels, each of its values loaded and stored once.
  template <int R, class T>
  void fold(std::size_t l, const T* const* rows) {
    const T* p[R];
    for (int r = 0; r < R; ++r) p[r] = rows[r];
    fold_rows<R>(lo.data() + l * n, hi.data() + l * n,
                 std::is_floating_point_v<A> ? nan.data() + l * n : nullptr, n, p);
  }
  // Line l takes in `count` rows of voxels, eight at a time and the rest in one pass.
  template <class T>
  void fold(std::size_t l, const T* const* rows, std::size_t count) {
    std::size_t i = 0;
    for (; i + 8 <= count; i += 8) fold<8>(l, rows + i);
    switch (count - i) {
      case 7: return fold<7>(l, rows + i);
      case 6: return fold<6>(l, rows + i);
      case 5: return fold<5>(l, rows + i);
      case 4: return fold<4>(l, rows + i);
      case 3: return fold<3>(l, rows + i);
      case 2: return fold<2>(l, rows + i);
      case 1: return fold<1>(l, rows + i);
      default: return;
    }
  }
  // Line l takes in line m.
  void merge(std::size_t l, std::size_t m) {
    merge_lines(lo.data() + l * n, hi.data() + l * n,
                std::is_floating_point_v<A> ? nan.data() + l * n : nullptr, lo.data() + m * n,
                hi.data() + m * n, std::is_floating_point_v<A> ? nan.data() + m * n : nullptr, n);
  }
};

template <class T>
void build_levels(const Volume& volume, const T* data, MinMaxPyramid& p, int threads) {
  using V = RangeValue<T>;
  using A = FoldValue<T>;
  const int wpc = p.words_per_cell;
  const std::int64_t nx = volume.dims()[0], ny = volume.dims()[1], nz = volume.dims()[2];
  const int workers =
      threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  // Level 0: the range of each cell's (S+1)^3 voxels. A cell row (cy, cz) folds its voxel rows
  // into one line, voxel by voxel along x, then that line into the cells, overlapping by one
  // voxel. Its rows shared with row cy + 1 are read again while still in cache; the voxel plane
  // shared with layer cz + 1 is folded once (into line 1 + cy, which that layer starts from), so
  // every voxel is read from memory once. A task is a slab of layers, several a thread.
  {
    const int s = p.cells[0];
    const int gx = p.grid[0][0], gy = p.grid[0][1], gz = p.grid[0][2];
    std::uint32_t* out = p.words.data() + p.offsets[0];
    std::vector<Lines<A>> scratch(static_cast<std::size_t>(workers)), cells(scratch.size());
    const int slab = std::max(1, gz / (4 * workers));
    parallel_tiles(gz, 1, slab, workers, [&](int c0, int, int c1, int, int thread) {
      Lines<A>& w = scratch[std::size_t(thread)];
      Lines<A>& cell = cells[std::size_t(thread)];  // one line's cells
      if (w.n == 0) {
        w.resize(std::size_t(gy) + 1, std::size_t(nx));
        cell.resize(1, std::size_t(gx));
      }
      std::vector<const T*> rows;
      const auto add_plane = [&](std::int64_t z, std::int64_t y0, std::int64_t y1) {
        for (std::int64_t y = y0; y <= y1; ++y) rows.push_back(data + (z * ny + y) * nx);
      };
      for (int cz = c0; cz < c1; ++cz) {
        const std::int64_t z0 = std::int64_t(cz) * s, z1 = std::min(z0 + s, nz - 1);
        const bool last_shared = z1 == z0 + s;
        for (int cy = 0; cy < gy; ++cy) {
          const std::int64_t y0 = std::int64_t(cy) * s, y1 = std::min(y0 + s, ny - 1);
          const std::size_t shared = 1 + std::size_t(cy);
          rows.clear();
          if (cz > c0)
            w.copy(shared, 0);
          else
            w.reset(0), add_plane(z0, y0, y1);
          for (std::int64_t z = z0 + 1; z <= z1 - (last_shared ? 1 : 0); ++z) add_plane(z, y0, y1);
          w.fold(0, rows.data(), rows.size());
          if (last_shared) {
            rows.clear();
            add_plane(z1, y0, y1);
            w.reset(shared);
            w.fold(shared, rows.data(), rows.size());
            w.merge(0, shared);
          }
          line_cells(w.lo.data(), w.hi.data(), w.nan.data(), std::size_t(nx), s, cell.lo.data(),
                     cell.hi.data(), cell.nan.data(), std::size_t(gx));
          for (int cx = 0; cx < gx; ++cx) {
            Range<V> c{V(cell.lo[std::size_t(cx)]), V(cell.hi[std::size_t(cx)])};
            if constexpr (std::is_floating_point_v<A>)  // a NaN: always active
              if (cell.nan[std::size_t(cx)]) c.add(std::numeric_limits<V>::quiet_NaN());
            store(c, out + ((std::size_t(cz) * gy + cy) * gx + std::size_t(cx)) * wpc);
          }
        }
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
