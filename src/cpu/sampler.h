// Trilinear sampling of a volume in index space, in its stored type, converted to float: the
// CPU side of the kernels' sample_volume() (the GPUs' is shaders/gpu_sampling.glsl).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "isocast/volume.h"
#include "shaders/shim.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace isocast::cpu {

template <class T>
class Sampler {
 public:
  // Positions are in the whole volume's index space; a brick (Volume::window()) holds the
  // voxels from its window's origin on, and its positions are clamped to the whole volume.
  explicit Sampler(const Volume& v)
      : data_(v.as<T>()),
        nx_(int(v.dims()[0])),
        ny_(int(v.dims()[1])),
        nz_(int(v.dims()[2])),
        ex_(int(v.window().origin[0]) + nx_),
        ey_(int(v.window().origin[1]) + ny_),
        ez_(int(v.window().origin[2]) + nz_),
        hx_(float(v.full_dims()[0] - 1)),
        hy_(float(v.full_dims()[1] - 1)),
        hz_(float(v.full_dims()[2] - 1)),
        sy_(std::size_t(nx_)),
        sz_(std::size_t(nx_) * std::size_t(ny_)),
        first_(std::size_t(v.window().origin[2]) * sz_ + std::size_t(v.window().origin[1]) * sy_ +
               std::size_t(v.window().origin[0])),
        flat_(nx_ < 2 || ny_ < 2 || nz_ < 2) {}

  // The least and largest of voxel cell (i, j, k)'s 8 voxels (counted from the window's
  // origin), as sample() reads them there (the far neighbours clamped to the voxels held).
  [[gnu::always_inline]] glm::vec2 corner_range(int i, int j, int k) const {
    return cell_range(i + ex_ - nx_, j + ey_ - ny_, k + ez_ - nz_);
  }

  // The least and largest of the voxels of voxel cells lo .. hi (counted from the window's
  // origin, lo <= hi), the far ones clamped as corner_range clamps them: the union of those
  // cells' corner_range, each voxel read once (a box of 2x2x2 cells has 27 voxels, against 64
  // cell by cell). -/+ infinity where one is NaN.
  ISOCAST_CLONED glm::vec2 box_range(glm::ivec3 lo, glm::ivec3 hi) const {
    const int ox = ex_ - nx_, oy = ey_ - ny_, oz = ez_ - nz_;
    const int x0 = lo.x + ox, y0 = lo.y + oy, z0 = lo.z + oz;
    const int x1 = std::min(hi.x + 1 + ox, ex_ - 1), y1 = std::min(hi.y + 1 + oy, ey_ - 1),
              z1 = std::min(hi.z + 1 + oz, ez_ - 1);
#if defined(__SSE2__)
    // 8-, 16-bit and float voxels: each row of the box one load of 16 bytes, its lanes past the
    // row masked, where that load stays inside the voxels held (all but a box at the very end).
    if constexpr (kSmallIntegers || std::is_same_v<T, float>) {
      constexpr int lanes = int(16 / sizeof(T));
      const std::size_t held = sz_ * std::size_t(nz_);
      if (x1 - x0 < lanes &&
          std::size_t(first_voxel(x0, y1, z1) - data_) + std::size_t(lanes) <= held)
        return box_range_rows(first_voxel(x0, y0, z0), x1 - x0 + 1, y1 - y0 + 1, z1 - z0 + 1);
    }
#endif
    T least = *first_voxel(x0, y0, z0), largest = least;
    bool nan = false;
    for (int k = z0; k <= z1; ++k)
      for (int j = y0; j <= y1; ++j) {
        const T* row = first_voxel(x0, j, k);
        for (int i = 0; i <= x1 - x0; ++i) {
          const T v = row[i];
          if constexpr (std::is_floating_point_v<T>) nan = nan || v != v;
          least = std::min(least, v);
          largest = std::max(largest, v);
        }
      }
    if (nan) return {-INFINITY, INFINITY};
    return {float(least), float(largest)};
  }

  // The same of voxel cell (i, j, k) in the whole volume's index space; -/+ infinity where one
  // is NaN (unordered: every isovalue is in range). Found in the voxels' own type and converted
  // after: every type converts to float monotonically, so that is the least and largest of the
  // floats cell_voxels gives.
  [[gnu::always_inline]] glm::vec2 cell_range(int i, int j, int k) const {
    const T* c = first_voxel(i, j, k);
    if (i + 1 < ex_ && j + 1 < ey_ && k + 1 < ez_) return voxel_range8(c, sy_, sz_);
    return range_tree(c, i + 1 < ex_ ? 1 : 0, j + 1 < ey_ ? sy_ : 0, k + 1 < ez_ ? sz_ : 0);
  }

  // cell_range and cell_voxels of a cell of the voxel grid the walks step through (kernel_walk
  // .glsl level_grid(0): its first voxel at most the second-to-last held along each axis that
  // holds two or more): its far voxels are clamped only along an axis that holds one voxel, so
  // where none does, they are read without a test a cell.
  [[gnu::always_inline]] glm::vec2 grid_cell_range(int i, int j, int k) const {
    if (flat_) return cell_range(i, j, k);
    return voxel_range8(first_voxel(i, j, k), sy_, sz_);
  }
  [[gnu::always_inline]] void grid_cell_voxels(int i, int j, int k, float* v) const {
    if (flat_) return cell_voxels(i, j, k, v);
    corners(first_voxel(i, j, k), 1, sy_, sz_, v);
  }

  // One isovalue's test of a grid cell before its range in float (kernel_exact.glsl cell_test):
  // bounds `below` and `above` far enough from the isovalue that a cell whose voxels are all at
  // or below `below` has its range, widened by its pad and rounded to float, below the
  // isovalue (range_sides: it holds nothing and is on the low side), and one whose voxels are
  // all at or above `above` has it above (nothing, the high side). With SSE2, for 8- and 16-bit
  // voxels (integers, 1/8 from the isovalue; a pad is at most 1/16 there) and float ones (a
  // cell's voxels must also lie within -/+ `limit`, at least 64 (|iso| + 1), which bounds its
  // pad by limit * 2^-20; the bounds are limit * 2^-18 from the isovalue). Elsewhere, for a
  // NaN or infinite isovalue and a volume one voxel thick, nothing is decided here.
  struct SideBounds {
    bool usable = false;
    int below_never = 0, above_never = 0;  // 1: a bound beyond the type's values
#if defined(__SSE2__)
    __m128i below, above;  // integers: in lanes8's 16-bit lanes, clamped to the type's values
    __m128 below_f, above_f, limit_f, neg_limit_f;  // floats
#endif
  };
  SideBounds side_bounds(float iso) const {
    SideBounds b;
#if defined(__SSE2__)
    if (flat_ || !std::isfinite(iso)) return b;
    if constexpr (kSmallIntegers) {
      constexpr double least = double(std::numeric_limits<T>::min());
      constexpr double largest = double(std::numeric_limits<T>::max());
      const double below = std::floor(double(iso) - 0.125), above = std::ceil(double(iso) + 0.125);
      const int offset = std::is_same_v<T, std::uint16_t> ? -32768 : 0;
      const auto lane = [&](double v) {
        return _mm_set1_epi16(short(int(std::clamp(v, least, largest)) + offset));
      };
      b.usable = true;
      b.below_never = below < least ? 1 : 0;
      b.above_never = above > largest ? 1 : 0;
      b.below = lane(below);
      b.above = lane(above);
    } else if constexpr (std::is_same_v<T, float>) {
      // Rounded outwards: the limit up, the bounds away from the isovalue.
      const double limit = double(std::nextafter(float(64.0 * (std::fabs(double(iso)) + 1.0)), INFINITY));
      if (!std::isfinite(limit)) return b;
      const double margin = limit * 0x1p-18;
      float below = float(double(iso) - margin), above = float(double(iso) + margin);
      if (double(below) > double(iso) - margin) below = std::nextafter(below, -INFINITY);
      if (double(above) < double(iso) + margin) above = std::nextafter(above, INFINITY);
      b.usable = true;
      b.below_f = _mm_set1_ps(below);
      b.above_f = _mm_set1_ps(above);
      b.limit_f = _mm_set1_ps(float(limit));
      b.neg_limit_f = _mm_set1_ps(-float(limit));
    }
#endif
    (void)iso;
    return b;
  }
  // 0: every voxel of grid cell (i, j, k) is at or below b's `below` (and, floats, at or above
  // -limit); 1: at or above its `above` (and at most limit); -1: neither, or b is not usable.
  // A NaN voxel is neither. The cell is counted from the window's first voxel, as the walks
  // count it: no index to move into the whole volume's and back.
  [[gnu::always_inline]] int grid_cell_side(int i, int j, int k, const SideBounds& b) const {
#if defined(__SSE2__)
    if constexpr (kSmallIntegers) {
      if (!b.usable) return -1;
      // Without a branch between the two: which one decides a cell is what the data says.
      const __m128i v = lanes8(held_voxel(i, j, k), sy_, sz_);
      const int over = _mm_movemask_epi8(_mm_cmpgt_epi16(v, b.below)) | b.below_never;
      const int under = _mm_movemask_epi8(_mm_cmplt_epi16(v, b.above)) | b.above_never;
      return over == 0 ? 0 : (under == 0 ? 1 : -1);
    } else if constexpr (std::is_same_v<T, float>) {
      if (!b.usable) return -1;
      const T* c = held_voxel(i, j, k);
      const __m128 slice0 = float_pairs(c, c + sy_), slice1 = float_pairs(c + sz_, c + sy_ + sz_);
      const __m128 low = _mm_and_ps(_mm_and_ps(_mm_cmple_ps(slice0, b.below_f), _mm_cmple_ps(slice1, b.below_f)),
                                    _mm_and_ps(_mm_cmpge_ps(slice0, b.neg_limit_f), _mm_cmpge_ps(slice1, b.neg_limit_f)));
      if (_mm_movemask_ps(low) == 15) return 0;
      const __m128 high = _mm_and_ps(_mm_and_ps(_mm_cmpge_ps(slice0, b.above_f), _mm_cmpge_ps(slice1, b.above_f)),
                                     _mm_and_ps(_mm_cmple_ps(slice0, b.limit_f), _mm_cmple_ps(slice1, b.limit_f)));
      if (_mm_movemask_ps(high) == 15) return 1;
    }
#endif
    (void)i, (void)j, (void)k, (void)b;
    return -1;
  }

  // Voxel cell (i, j, k)'s 8 voxels in the whole volume's index space (bit 0 x, bit 1 y, bit 2
  // z), the far ones clamped as sample() clamps them: the exact intersection's reads.
  [[gnu::always_inline]] void cell_voxels(int i, int j, int k, float* v) const {
    const T* c = first_voxel(i, j, k);
    if (i + 1 < ex_ && j + 1 < ey_ && k + 1 < ez_)  // none clamped: fixed offsets
      corners(c, 1, sy_, sz_, v);
    else
      corners(c, i + 1 < ex_ ? 1 : 0, j + 1 < ey_ ? sy_ : 0, k + 1 < ez_ ? sz_ : 0, v);
  }

  // The 24 voxels beside voxel cell (i, j, k) that its gradient reads (kernel_exact.glsl's
  // load_neighbours): for corner v (bit 0 x, bit 1 y, bit 2 z), its neighbour outside the cell
  // along x, y and z, each as voxel() reads it. Away from the border none is clamped, and they
  // are read at fixed offsets from the cell's first voxel.
  [[gnu::always_inline]] void cell_neighbours(int i, int j, int k, float* o) const {
    const int ox = ex_ - nx_, oy = ey_ - ny_, oz = ez_ - nz_;
    if (i > ox && i + 2 < ex_ && j > oy && j + 2 < ey_ && k > oz && k + 2 < ez_) {
      const std::ptrdiff_t sy = std::ptrdiff_t(sy_), sz = std::ptrdiff_t(sz_);
      const T* c = first_voxel(i, j, k);
#pragma GCC unroll 8
      for (int v = 0; v < 8; ++v) {
        const int x = v & 1, y = (v >> 1) & 1, z = (v >> 2) & 1;
        const T* p = c + (x + y * sy + z * sz);
        o[3 * v] = float(p[x != 0 ? 1 : -1]);
        o[3 * v + 1] = float(p[y != 0 ? sy : -sy]);
        o[3 * v + 2] = float(p[z != 0 ? sz : -sz]);
      }
      return;
    }
    for (int v = 0; v < 8; ++v) {
      const int x = i + (v & 1), y = j + ((v >> 1) & 1), z = k + ((v >> 2) & 1);
      o[3 * v] = voxel((v & 1) != 0 ? x + 1 : x - 1, y, z);
      o[3 * v + 1] = voxel(x, (v & 2) != 0 ? y + 1 : y - 1, z);
      o[3 * v + 2] = voxel(x, y, (v & 4) != 0 ? z + 1 : z - 1);
    }
  }

  // One voxel, its whole-volume index clamped to the voxels held.
  [[gnu::always_inline]] float voxel(int i, int j, int k) const {
    const int ox = ex_ - nx_, oy = ey_ - ny_, oz = ez_ - nz_;
    i = std::clamp(i, ox, ex_ - 1), j = std::clamp(j, oy, ey_ - 1), k = std::clamp(k, oz, ez_ - 1);
    return float(
        data_[std::size_t(k - oz) * sz_ + std::size_t(j - oy) * sy_ + std::size_t(i - ox)]);
  }

  // Voxel centres sit at integer coordinates; positions are clamped to [0, n-1] per axis. A
  // brick reads the voxels it holds: its ghost voxels cover every sample of its part
  // (part_voxels; validate_settings refuses a brick that lacks them), so a whole volume and a
  // brick take the same instructions, the brick's index moved by its window's first voxel.
  [[gnu::always_inline]] float sample(glm::vec3 p) const {
    const float x = std::clamp(p.x, 0.0f, hx_);
    const float y = std::clamp(p.y, 0.0f, hy_);
    const float z = std::clamp(p.z, 0.0f, hz_);
    const int i = int(x), j = int(y), k = int(z);
    const float fx = x - float(i), fy = y - float(j), fz = z - float(k);
    const std::size_t di = i + 1 < ex_ ? 1 : 0;
    const std::size_t dj = j + 1 < ey_ ? sy_ : 0;
    const std::size_t dk = k + 1 < ez_ ? sz_ : 0;
    const T* c = first_voxel(i, j, k);
    const float c00 = lerp(float(c[0]), float(c[di]), fx);
    const float c10 = lerp(float(c[dj]), float(c[dj + di]), fx);
    const float c01 = lerp(float(c[dk]), float(c[dk + di]), fx);
    const float c11 = lerp(float(c[dk + dj]), float(c[dk + dj + di]), fx);
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
  }

 private:
  static constexpr bool kSixteenBits =
      std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint16_t>;
  static constexpr bool kSmallIntegers =
      kSixteenBits || std::is_same_v<T, std::int8_t> || std::is_same_v<T, std::uint8_t>;
  // Voxel (i, j, k) of the whole volume's index space among those held. Unsigned arithmetic
  // wraps, so subtracting the window's first voxel last is exact.
  [[gnu::always_inline]] const T* first_voxel(int i, int j, int k) const {
    return data_ + (std::size_t(k) * sz_ + std::size_t(j) * sy_ + std::size_t(i) - first_);
  }
  // Voxel (i, j, k) counted from the window's first voxel.
  [[gnu::always_inline]] const T* held_voxel(int i, int j, int k) const {
    return data_ + (std::size_t(k) * sz_ + std::size_t(j) * sy_ + std::size_t(i));
  }
  [[gnu::always_inline]] static float lerp(float a, float b, float t) { return a + (b - a) * t; }
  [[gnu::always_inline]] static void corners(const T* c, std::size_t di, std::size_t dj,
                                             std::size_t dk, float* v) {
    v[0] = float(c[0]), v[1] = float(c[di]), v[2] = float(c[dj]), v[3] = float(c[dj + di]);
    v[4] = float(c[dk]), v[5] = float(c[dk + di]), v[6] = float(c[dk + dj]);
    v[7] = float(c[dk + dj + di]);
  }
  // The range of the 8 voxels of a cell away from the far border: 4 pairs of neighbours along
  // x, at c, c + dj, c + dk and c + dj + dk.
  [[gnu::always_inline]] static glm::vec2 voxel_range8(const T* c, std::size_t dj,
                                                       std::size_t dk) {
#if defined(__SSE2__)
    if constexpr (kSixteenBits) {
      const __m128i v = lanes8(c, dj, dk);
      return reduce16(v, v);
    } else if constexpr (std::is_same_v<T, float>) {
      const __m128 a = float_pairs(c, c + dj), b = float_pairs(c + dk, c + dj + dk);
      const __m128 nan = _mm_or_ps(_mm_cmpunord_ps(a, a), _mm_cmpunord_ps(b, b));
      if (_mm_movemask_ps(nan) != 0) return {-INFINITY, INFINITY};
      return reduce_ps(_mm_min_ps(a, b), _mm_max_ps(a, b));
    }
#endif
    return range_tree(c, 1, dj, dk);
  }
  // The same, any type, with the corners at offsets di, dj, dk (0 where clamped): a min/max
  // tree in the voxels' own type.
  [[gnu::always_inline]] static glm::vec2 range_tree(const T* c, std::size_t di, std::size_t dj,
                                                     std::size_t dk) {
    const T v[8] = {c[0], c[di], c[dj], c[dj + di], c[dk], c[dk + di], c[dk + dj], c[dk + dj + di]};
    if constexpr (std::is_floating_point_v<T>) {
      for (const T f : v)
        if (f != f) return {-INFINITY, INFINITY};
    }
    const T lo = std::min(std::min(std::min(v[0], v[1]), std::min(v[2], v[3])),
                          std::min(std::min(v[4], v[5]), std::min(v[6], v[7])));
    const T hi = std::max(std::max(std::max(v[0], v[1]), std::max(v[2], v[3])),
                          std::max(std::max(v[4], v[5]), std::max(v[6], v[7])));
    return {float(lo), float(hi)};
  }
#if defined(__SSE2__)
  // Two neighbouring voxels as one lane: 16-bit ones as 32 bits, 8-bit ones as 16.
  [[gnu::always_inline]] static auto pair(const T* p) {
    std::conditional_t<sizeof(T) == 1, short, int> v;
    static_assert(sizeof v == 2 * sizeof(T));
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  // 16-bit voxels as 8 signed lanes: unsigned ones ordered as signed by flipping their top bit.
  [[gnu::always_inline]] static __m128i sign_flip() {
    return _mm_set1_epi16(std::is_same_v<T, std::uint16_t> ? -32768 : 0);
  }
  // The 8 voxels of a cell away from the far border, 8- or 16-bit ones, in those 16-bit lanes:
  // 4 pairs of neighbours along x, at c, c + dj, c + dk and c + dj + dk.
  [[gnu::always_inline]] static __m128i lanes8(const T* c, std::size_t dj, std::size_t dk) {
    if constexpr (kSixteenBits) {
      return _mm_xor_si128(_mm_setr_epi32(pair(c), pair(c + dj), pair(c + dk), pair(c + dj + dk)),
                           sign_flip());
    } else {  // 8 bits: 4 pairs of bytes, widened
      const __m128i bytes = _mm_setr_epi16(pair(c), pair(c + dj), pair(c + dk),
                                           pair(c + dj + dk), 0, 0, 0, 0);
      if constexpr (std::is_same_v<T, std::uint8_t>)
        return _mm_unpacklo_epi8(bytes, _mm_setzero_si128());
      else
        return _mm_srai_epi16(_mm_unpacklo_epi8(bytes, bytes), 8);
    }
  }
  // The least and largest of a box of voxels from `first`, `w` (at most a register's lanes)
  // by `h` by `d`, whose rows may all be read 16 bytes long: in the voxels' own type, signed
  // or unsigned ones ordered as unsigned bytes (8 bits) or signed halves (16) by a flipped top
  // bit; the lanes past a row take the neutral value of each side (a float zero's sign may
  // differ from the voxel-by-voxel loop's, which no comparison sees).
  [[gnu::always_inline]] glm::vec2 box_range_rows(const T* first, int w, int h, int d) const {
    const auto each_row = [&](auto&& take) {
      for (int k = 0; k < d; ++k)
        for (int j = 0; j < h; ++j)
          take(first + (std::size_t(k) * sz_ + std::size_t(j) * sy_));
    };
    if constexpr (std::is_same_v<T, float>) {  // -/+ infinity where one is NaN, as box_range
      const __m128 keep = _mm_cmplt_ps(_mm_setr_ps(0, 1, 2, 3), _mm_set1_ps(float(w)));
      const __m128 fill_lo = _mm_andnot_ps(keep, _mm_set1_ps(INFINITY));
      const __m128 fill_hi = _mm_andnot_ps(keep, _mm_set1_ps(-INFINITY));
      __m128 lo = _mm_set1_ps(INFINITY), hi = _mm_set1_ps(-INFINITY), nan = _mm_setzero_ps();
      each_row([&](const T* row) {
        const __m128 v = _mm_and_ps(keep, _mm_loadu_ps(row));
        nan = _mm_or_ps(nan, _mm_cmpunord_ps(v, v));
        lo = _mm_min_ps(lo, _mm_or_ps(v, fill_lo));
        hi = _mm_max_ps(hi, _mm_or_ps(v, fill_hi));
      });
      if (_mm_movemask_ps(nan) != 0) return {-INFINITY, INFINITY};
      return reduce_ps(lo, hi);
    } else if constexpr (kSixteenBits) {
      const __m128i keep = _mm_cmplt_epi16(_mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7), _mm_set1_epi16(short(w)));
      const __m128i fill_lo = _mm_andnot_si128(keep, _mm_set1_epi16(32767));
      const __m128i fill_hi = _mm_andnot_si128(keep, _mm_set1_epi16(-32768));
      __m128i lo = _mm_set1_epi16(32767), hi = _mm_set1_epi16(-32768);
      each_row([&](const T* row) {
        const __m128i v = _mm_and_si128(keep, _mm_xor_si128(load16(row), sign_flip()));
        lo = _mm_min_epi16(lo, _mm_or_si128(v, fill_lo));
        hi = _mm_max_epi16(hi, _mm_or_si128(v, fill_hi));
      });
      return reduce16(lo, hi);
    } else {
      const __m128i flip = _mm_set1_epi8(std::is_same_v<T, std::int8_t> ? char(-128) : char(0));
      const __m128i keep = _mm_cmplt_epi8(
          _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15), _mm_set1_epi8(char(w)));
      const __m128i fill_lo = _mm_andnot_si128(keep, _mm_set1_epi8(char(-1)));
      __m128i lo = _mm_set1_epi8(char(-1)), hi = _mm_setzero_si128();
      each_row([&](const T* row) {
        const __m128i v = _mm_and_si128(keep, _mm_xor_si128(load16(row), flip));
        lo = _mm_min_epu8(lo, _mm_or_si128(v, fill_lo));
        hi = _mm_max_epu8(hi, v);  // the masked lanes are 0, the neutral value
      });
      lo = _mm_min_epu8(lo, _mm_srli_si128(lo, 8)), hi = _mm_max_epu8(hi, _mm_srli_si128(hi, 8));
      lo = _mm_min_epu8(lo, _mm_srli_si128(lo, 4)), hi = _mm_max_epu8(hi, _mm_srli_si128(hi, 4));
      lo = _mm_min_epu8(lo, _mm_srli_si128(lo, 2)), hi = _mm_max_epu8(hi, _mm_srli_si128(hi, 2));
      lo = _mm_min_epu8(lo, _mm_srli_si128(lo, 1)), hi = _mm_max_epu8(hi, _mm_srli_si128(hi, 1));
      lo = _mm_xor_si128(lo, flip), hi = _mm_xor_si128(hi, flip);
      const auto byte = [](__m128i x) { return T(std::uint8_t(_mm_cvtsi128_si32(x) & 0xFF)); };
      return {float(byte(lo)), float(byte(hi))};
    }
  }
  // Two pairs of neighbouring float voxels, at p and q, as 4 lanes.
  [[gnu::always_inline]] static __m128 float_pairs(const T* p, const T* q) {
    return _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(p)),
                        reinterpret_cast<const __m64*>(q));
  }
  [[gnu::always_inline]] static __m128i load16(const T* p) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  }
  // The least of lo's lanes and the largest of hi's, as the voxels' floats: 16-bit lanes in
  // sign_flip's order (reduce16), floats (reduce_ps).
  [[gnu::always_inline]] static glm::vec2 reduce16(__m128i lo, __m128i hi) {
    lo = _mm_min_epi16(lo, _mm_srli_si128(lo, 8)), hi = _mm_max_epi16(hi, _mm_srli_si128(hi, 8));
    lo = _mm_min_epi16(lo, _mm_srli_si128(lo, 4)), hi = _mm_max_epi16(hi, _mm_srli_si128(hi, 4));
    lo = _mm_min_epi16(lo, _mm_srli_si128(lo, 2)), hi = _mm_max_epi16(hi, _mm_srli_si128(hi, 2));
    lo = _mm_xor_si128(lo, sign_flip()), hi = _mm_xor_si128(hi, sign_flip());
    return {float(T(_mm_cvtsi128_si32(lo))), float(T(_mm_cvtsi128_si32(hi)))};
  }
  [[gnu::always_inline]] static glm::vec2 reduce_ps(__m128 lo, __m128 hi) {
    lo = _mm_min_ps(lo, _mm_movehl_ps(lo, lo)), hi = _mm_max_ps(hi, _mm_movehl_ps(hi, hi));
    lo = _mm_min_ss(lo, _mm_shuffle_ps(lo, lo, 1)), hi = _mm_max_ss(hi, _mm_shuffle_ps(hi, hi, 1));
    return {_mm_cvtss_f32(lo), _mm_cvtss_f32(hi)};
  }
#endif
  const T* data_;
  int nx_, ny_, nz_;    // the voxels held
  int ex_, ey_, ez_;    // one past the last of them, in the whole volume
  float hx_, hy_, hz_;  // the whole volume's box of voxel centres
  std::size_t sy_, sz_;
  std::size_t first_;  // the index the first voxel held would have in the window's rows
  bool flat_;          // an axis holds a single voxel
};

}  // namespace isocast::cpu
