// Procedural test volumes. Fields are signed distances (positive inside) where possible, so the
// isosurface at 0 is the analytic shape and trilinear interpolation stays close to it.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/series.h"

namespace isocast {
namespace {

// The balloon's radius at `time`: 0.15 size at 0, growing to 0.4 size at 1.
double balloon_radius(int size, double time) {
  return (0.15 + 0.25 * std::clamp(time, 0.0, 1.0)) * size;
}

// Unit spacing, centred on the world origin.
Geometry builtin_geometry(int size) {
  Geometry g;
  const double c = (size - 1) * 0.5;
  g.origin = {-c, -c, -c};
  return g;
}

// Fills a float volume centred on the origin with f(world position): the whole size^3 grid, or
// only the voxels of `region` (a brick, which never exists whole), slices spread over threads.
Volume field_volume(const std::string& name, int size, const std::optional<VoxelBox>& region,
                    const std::function<float(Vec3)>& f) {
  const Dims full{size, size, size};
  const VoxelBox box = region.value_or(VoxelBox{{0, 0, 0}, full});
  if (region) check_voxel_box(box, full, "builtin:" + name);
  Volume v = Volume::allocate(box.size, ScalarType::Float32, "builtin:" + name);
  v.set_geometry(builtin_geometry(size));
  if (region) v.set_window(box, full);
  const double c = (size - 1) * 0.5;  // the centre voxel sits at the world origin
  float* data = v.as<float>();
  const std::int64_t nx = box.size[0], ny = box.size[1], nz = box.size[2];
  const int threads = int(std::clamp<std::int64_t>(std::thread::hardware_concurrency(), 1, nz));
  auto fill = [&](int t) {
    for (std::int64_t k = t; k < nz; k += threads) {
      float* p = data + std::size_t(k * ny * nx);
      const double z = double(box.origin[2] + k) - c;
      for (std::int64_t j = 0; j < ny; ++j)
        for (std::int64_t i = 0; i < nx; ++i)
          *p++ = f({double(box.origin[0] + i) - c, double(box.origin[1] + j) - c, z});
    }
  };
  // Slices t, t + threads, ... on thread t; thread 0 is this one (the web build's
  // single-threaded module can start no other).
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(fill, t);
  fill(0);
  for (auto& th : pool) th.join();
  return v;
}

double distance_to_segment(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return length(p - (a + ab * t));
}

Rgba rgb(float r, float g, float b, float a = 1) {
  return {r, g, b, a};
}

}  // namespace

const std::vector<std::string>& builtin_names() {
  static const std::vector<std::string> names{"sphere", "torus", "shells", "filaments",
                                              "blobs",  "noise", "ribs"};
  return names;
}

const std::vector<std::string>& moving_builtin_names() {
  static const std::vector<std::string> names{"metaballs", "balloon"};
  return names;
}

VolumeSeries builtin_series(const std::string& name, int size, int steps) {
  const auto& moving = moving_builtin_names();
  if (std::find(moving.begin(), moving.end(), name) == moving.end()) steps = 1;
  if (size < 8 || size > kMaxBuiltinSize)
    throw InputError("builtin:" + name + ": size " + std::to_string(size) + " is outside 8.." +
                     std::to_string(kMaxBuiltinSize));
  const VolumeHeader h{{size, size, size}, ScalarType::Float32, builtin_geometry(size)};
  if (name == "balloon" && steps > 1) {
    // Each step is radius(t) - |p|: the distances once, then a subtraction a step, as cheap as
    // reading a file's step, so that playing measures the renderer rather than sqrt.
    // The same floats as make_builtin's. Made by the first step read, not when the series is
    // opened (`render --time` of a built-in reads no step of it).
    struct Distances {
      std::once_flag made;
      Volume volume;
    };
    const auto distances = std::make_shared<Distances>();
    return VolumeSeries::generated("builtin:" + name, h, steps, [=](std::int64_t t) {
      std::call_once(distances->made, [&] {
        distances->volume =
            field_volume(name, size, std::nullopt, [](Vec3 p) { return float(length(p)); });
      });
      const Volume& distance = distances->volume;
      Volume v = Volume::allocate(distance.dims(), ScalarType::Float32, "builtin:" + name);
      v.set_geometry(distance.geometry());
      v.source = "builtin:" + name;
      const float r = float(balloon_radius(size, double(t) / steps));
      const float* d = distance.as<float>();
      float* out = v.as<float>();
      for (std::size_t i = 0; i < v.voxel_count(); ++i) out[i] = r - d[i];
      return v;
    });
  }
  return VolumeSeries::generated("builtin:" + name, h, steps, [=](std::int64_t t) {
    return make_builtin(name, size, double(t) / steps).volume;
  });
}

BuiltinVolume make_builtin(const std::string& name, int size, double time,
                           const std::optional<VoxelBox>& region) {
  const int max_size = region ? kMaxBuiltinBrickedSize : kMaxBuiltinSize;
  if (size < 8 || size > max_size)
    throw InputError("builtin:" + name + ": size " + std::to_string(size) + " is outside 8.." +
                     std::to_string(max_size));
  // Every field below is a function of the position alone (their random features are drawn
  // from fixed seeds first), so a brick's voxels are the whole volume's.
  auto sample_field = [&](const std::string& n, int sz, const std::function<float(Vec3)>& f) {
    return field_volume(n, sz, region, f);
  };
  BuiltinVolume b;
  const double s = size;
  if (name == "sphere") {
    b.sphere_radius = 0.35 * s;
    b.volume = sample_field(name, size, [&](Vec3 p) { return float(b.sphere_radius - length(p)); });
    b.surfaces = {{0.0, rgb(0.9f, 0.75f, 0.6f)}};
    b.description = "a sphere of radius 0.35*size; the field is its signed distance";
  } else if (name == "torus") {
    const double major = 0.28 * s, minor = 0.1 * s;
    b.volume = sample_field(name, size, [&](Vec3 p) {
      const double q = std::hypot(p.x, p.y) - major;
      return float(minor - std::hypot(q, p.z));
    });
    b.surfaces = {{0.0, rgb(0.7f, 0.8f, 0.95f)}};
    b.description = "a torus about z, radii 0.28*size and 0.1*size; signed distance";
  } else if (name == "shells") {
    // Distance from the centre; three nested spheres, two transparent around an opaque core.
    b.volume = sample_field(name, size, [&](Vec3 p) { return float(length(p)); });
    b.surfaces = {{0.4 * s, rgb(0.3f, 0.6f, 1.0f, 0.25f)},
                  {0.28 * s, rgb(1.0f, 0.8f, 0.3f, 0.4f)},
                  {0.15 * s, rgb(0.9f, 0.3f, 0.2f, 1.0f)}};
    b.description = "distance from the centre: nested shells at 0.4, 0.28, 0.15 * size";
  } else if (name == "filaments") {
    // Thin straight tubes of radius 0.6..2 voxels between random points: features narrower on
    // screen than a few pixels, the hard case for the two-pass culling.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> pos(-0.42 * s, 0.42 * s), rad(0.6, 2.0);
    struct Tube {
      Vec3 a, b;
      double r;
    };
    std::vector<Tube> tubes(24);
    for (auto& t : tubes)
      t = {{pos(rng), pos(rng), pos(rng)}, {pos(rng), pos(rng), pos(rng)}, rad(rng)};
    b.min_feature_radius = 0.6;
    for (const auto& t : tubes) b.features.push_back({t.a, t.b, t.r});
    b.volume = sample_field(name, size, [&](Vec3 p) {
      double f = -1e9;
      for (const auto& t : tubes) f = std::max(f, t.r - distance_to_segment(p, t.a, t.b));
      return float(std::max(f, -8.0));
    });
    b.surfaces = {{0.0, rgb(0.95f, 0.9f, 0.5f)}};
    b.description = "24 thin tubes of radius 0.6..2 voxels; signed distance";
  } else if (name == "blobs") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(-0.45 * s, 0.45 * s), rad(1.0, 4.0);
    struct Blob {
      Vec3 c;
      double r;
    };
    std::vector<Blob> blobs(60);
    for (auto& bl : blobs) bl = {{pos(rng), pos(rng), pos(rng)}, rad(rng)};
    b.min_feature_radius = 1.0;
    for (const auto& bl : blobs) b.features.push_back({bl.c, bl.c, bl.r});
    b.volume = sample_field(name, size, [&](Vec3 p) {
      double f = -1e9;
      for (const auto& bl : blobs) f = std::max(f, bl.r - length(p - bl.c));
      return float(std::max(f, -8.0));
    });
    b.surfaces = {{0.0, rgb(0.6f, 0.95f, 0.6f)}};
    b.description = "60 small isolated spheres of radius 1..4 voxels; signed distance";
  } else if (name == "ribs") {
    // What breaks a lossy two-pass method: rods and plates 0.5..2 voxels thick, at several
    // orientations, in front of and around a larger body (a chest's ribs, vessels and sternum),
    // so that thin structures fall between the rays of a coarse image with surface behind them.
    struct Rod {
      Vec3 a, b;
      double r;
    };
    struct Ring {  // a rib: a circle of radius R about axis n through c, tube radius r
      Vec3 c, n;
      double big_r, r;
    };
    struct Plate {  // a disc of radius rho, thickness t, normal n
      Vec3 c, n;
      double rho, t;
    };
    std::vector<Ring> rings;
    for (int k = 0; k < 7; ++k) {
      const double z = (-0.3 + 0.1 * k) * s, tilt = 0.15 * (k - 3);
      rings.push_back({{0, 0, z}, normalize({0, std::sin(tilt), std::cos(tilt)}), 0.36 * s,
                       0.25 + 0.125 * k});  // radii 0.25..1 voxel: 0.5..2 thick
    }
    const std::vector<Rod> rods = {
        {{-0.4 * s, -0.42 * s, -0.05 * s}, {0.4 * s, -0.42 * s, 0.05 * s}, 0.25},
        {{-0.05 * s, -0.44 * s, -0.4 * s}, {0.05 * s, -0.44 * s, 0.4 * s}, 0.5},
        {{-0.35 * s, -0.4 * s, -0.35 * s}, {0.35 * s, -0.46 * s, 0.35 * s}, 0.75},
        {{-0.3 * s, -0.3 * s, 0.42 * s}, {0.3 * s, 0.3 * s, 0.42 * s}, 1.0},
        {{0.42 * s, -0.3 * s, -0.3 * s}, {0.42 * s, 0.3 * s, 0.3 * s}, 0.35}};
    const std::vector<Plate> plates = {
        {{0, -0.47 * s, 0}, normalize({0, 1, 0.1}), 0.12 * s, 0.5},
        {{-0.44 * s, 0, 0.1 * s}, normalize({1, 0.3, 0}), 0.14 * s, 1.0},
        {{0.2 * s, 0.2 * s, -0.45 * s}, normalize({0.2, 0.3, 1}), 0.1 * s, 2.0}};
    b.min_feature_radius = 0.25;
    for (const auto& r : rods) b.features.push_back({r.a, r.b, r.r});
    b.volume = sample_field(name, size, [&](Vec3 p) {
      const Vec3 q = {p.x / 0.22, p.y / 0.16, p.z / 0.3};  // the body, an ellipsoid
      double f = (1 - length(q) / s) * 0.16 * s;
      for (const auto& r : rods) f = std::max(f, r.r - distance_to_segment(p, r.a, r.b));
      for (const auto& g : rings) {
        const Vec3 d = p - g.c;
        const double along = dot(d, g.n);
        const double across = length(d - g.n * along) - g.big_r;
        f = std::max(f, g.r - std::hypot(across, along));
      }
      for (const auto& pl : plates) {
        const Vec3 d = p - pl.c;
        const double along = dot(d, pl.n);
        const double across = length(d - pl.n * along);
        f = std::max(f, std::min(pl.t / 2 - std::abs(along), pl.rho - across));
      }
      return float(std::max(f, -8.0));
    });
    b.surfaces = {{0.0, rgb(0.95f, 0.92f, 0.85f)}};
    b.description =
        "a body inside rods, rings and plates 0.5..2 voxels thick at several orientations; "
        "signed distance";
  } else if (name == "noise") {
    // A smooth band-limited field: the sum of a few fixed sinusoid octaves.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    struct Wave {
      Vec3 k;
      double phase, amp;
    };
    std::vector<Wave> waves;
    for (int octave = 0; octave < 4; ++octave)
      for (int i = 0; i < 4; ++i) {
        Vec3 d = normalize({u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
        const double freq = 2 * 3.14159265358979 * (2 << octave) / s;
        waves.push_back({d * freq, u(rng) * 6.283, 1.0 / (1 << octave)});
      }
    b.volume = sample_field(name, size, [&](Vec3 p) {
      double f = 0;
      for (const auto& w : waves) f += w.amp * std::sin(dot(w.k, p) + w.phase);
      return float(f);
    });
    b.surfaces = {{0.8, rgb(0.85f, 0.6f, 0.9f)}};
    b.description = "a smooth random field (sum of sinusoids), iso 0.8";
  } else if (name == "metaballs") {
    // Five Gaussian blobs on Lissajous paths that merge and split: a volume that changes every
    // frame, so nothing computed from an earlier frame can be reused.
    constexpr double kTau = 6.283185307179586;
    struct Ball { Vec3 c; double sigma; };
    std::vector<Ball> balls;
    for (int i = 0; i < 5; ++i) {
      const double ph = kTau * (time + 0.2 * i);
      balls.push_back({Vec3{std::sin(ph * (1 + i % 2)), std::cos(ph * (2 - i % 2) + i),
                            std::sin(ph + 2.0 * i)} * (0.28 * s),
                       (0.07 + 0.015 * i) * s});
    }
    b.volume = sample_field(name, size, [&](Vec3 p) {
      double f = 0;
      for (const auto& bl : balls) {
        const Vec3 d = p - bl.c;
        f += std::exp(-dot(d, d) / (2 * bl.sigma * bl.sigma));
      }
      return float(f);
    });
    b.surfaces = {{0.5, rgb(0.95f, 0.55f, 0.4f)}};
    b.description = "five moving Gaussian blobs (iso 0.5); animated by time";
  } else if (name == "balloon") {
    // A sphere whose radius grows with time, 0.15*size at 0 to 0.4*size at 1: a time series
    // with a known answer at every step.
    b.sphere_radius = balloon_radius(size, time);
    const float r = float(b.sphere_radius);
    b.volume = sample_field(name, size, [&](Vec3 p) { return r - float(length(p)); });
    b.surfaces = {{0.0, rgb(0.6f, 0.85f, 0.7f)}};
    b.description = "a sphere whose radius grows from 0.15*size to 0.4*size over time 0..1";
  } else {
    std::string known;
    for (const auto& n : builtin_names()) known += (known.empty() ? "" : ", ") + n;
    for (const auto& n : moving_builtin_names()) known += ", " + n;
    throw InputError("builtin:" + name + ": unknown built-in volume; known: " + known);
  }
  b.volume.source = "builtin:" + name;
  return b;
}

}  // namespace isocast
