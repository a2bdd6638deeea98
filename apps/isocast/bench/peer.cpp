#include "peer.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast::bench {
namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string triple(Vec3 v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g", v.x, v.y, v.z);
  return buf;
}

// The last line of the peer's log, for a failure message.
std::string last_line(const std::string& path) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

VtkCamera vtk_camera(const Volume& volume, const Camera& c) {
  const Vec3 s = volume.geometry().spacing;
  auto point = [&](Vec3 w) { return hadamard(s, volume.to_index(w)); };
  // Directions map by the linear part only: the difference of two mapped points.
  auto direction = [&](Vec3 d) { return point(c.eye + d) - point(c.eye); };
  Vec3 lo, hi;
  volume.world_bounds(lo, hi);
  const double distance = std::max(dot((lo + hi) * 0.5 - c.eye, c.forward), 1e-6);
  VtkCamera v;
  v.eye = point(c.eye);
  v.focal = point(c.eye + c.forward * distance);
  v.up = normalize(direction(c.up));
  v.orthographic = c.orthographic;
  v.view_angle_deg = 2 * std::atan(c.half_height) * 180 / 3.14159265358979323846;
  v.parallel_scale = c.half_height;
  v.mirrored = determinant(volume.geometry().direction) < 0;
  return v;
}

std::string write_peer_raw(const Volume& volume, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot write the peer's raw volume");
  const ScalarType t = volume.type();
  const bool native = t == ScalarType::UInt8 || t == ScalarType::Int8 || t == ScalarType::UInt16 ||
                      t == ScalarType::Int16 || t == ScalarType::Float32;
  if (native) {
    f.write(static_cast<const char*>(volume.data()), std::streamsize(volume.byte_size()));
  } else {
    visit_scalar(volume, [&](const auto* src) {
      std::vector<float> chunk;
      const std::size_t count = volume.voxel_count(), step = std::size_t(1) << 20;
      for (std::size_t p = 0; p < count; p += step) {
        chunk.assign(src + p, src + std::min(count, p + step));
        f.write(reinterpret_cast<const char*>(chunk.data()),
                std::streamsize(chunk.size() * sizeof(float)));
      }
    });
  }
  if (!f) throw InputError(path + ": cannot write the peer's raw volume");
  return native ? scalar_name(t) : "float32";
}

double new_iso_step(const Volume& volume) {
  const ValueRange r = volume.range();
  return 1e-3 * std::max(r.max - r.min, 1e-30);
}

Agreement agreement(const Image<Rgba8>& peer, const Image<float>& peer_depth, const Frame& ours,
                    bool mirrored, double voxel) {
  const int w = ours.color.width, h = ours.color.height;
  const bool depth = peer_depth.width == w && peer_depth.height == h;
  Agreement a;
  std::vector<double> errors;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int px = mirrored ? w - 1 - x : x;
      const Rgba8 p = peer.at(px, y);
      const bool peer_hit = depth ? !std::isnan(peer_depth.at(px, y)) : p.r || p.g || p.b;
      const bool our_hit = ours.layer.at(x, y) != kMissLayer;
      a.hit_miss += peer_hit != our_hit;
      if (!peer_hit || !our_hit) continue;
      ++a.both_hit;
      if (depth) errors.push_back(std::abs(peer_depth.at(px, y) - ours.depth.at(x, y)) / voxel);
    }
  a.share = double(a.hit_miss) / (double(w) * h);
  if (!errors.empty()) {
    // Nearest rank: the smallest error that at least q of the pixels do not exceed.
    auto quantile = [&](double q) {
      const std::size_t k = std::size_t(std::ceil(q * double(errors.size()))) - 1;
      std::nth_element(errors.begin(), errors.begin() + std::ptrdiff_t(k), errors.end());
      return errors[k];
    };
    a.depth_median = quantile(0.5);
    a.depth_p95 = quantile(0.95);
  }
  return a;
}

PeerRow run_peer(const PeerJob& job, const Volume& volume, const Camera& camera,
                 const std::vector<Surface>& surfaces, const Frame& ours) {
  PeerRow row;
  row.mode = job.mode;
  row.width = camera.width;
  row.height = camera.height;
  if (!std::filesystem::exists(job.script)) {
    row.reason = job.script + " not found";
    row.unavailable = true;
    return row;
  }
  const VtkCamera vc = vtk_camera(volume, camera);
  const Dims d = volume.dims();
  const Vec3 s = volume.geometry().spacing;
  const std::string png = job.work_prefix + ".png", json = job.work_prefix + ".json",
                    log = job.work_prefix + ".log", depth = job.work_prefix + ".depth";
  // Every value as --option=VALUE: argparse takes "-12.5,3,4" after a space for an option.
  std::ostringstream cmd;
  cmd << quote(job.python) << " " << quote(job.script) << " --mode=" << job.mode
      << " --raw=" << quote(job.raw_path) << " --dims=" << d[0] << "," << d[1] << "," << d[2]
      << " --type=" << job.raw_type << " --spacing=" << triple(s);
  for (const Surface& sf : surfaces) cmd << " --isovalue=" << sf.value;
  cmd << " --eye=" << triple(vc.eye) << " --focal=" << triple(vc.focal)
      << " --up=" << triple(vc.up);
  if (vc.orthographic)
    cmd << " --parallel-scale=" << vc.parallel_scale;
  else
    cmd << " --view-angle=" << vc.view_angle_deg;
  cmd << " --size=" << camera.width << "x" << camera.height << " --frames=" << job.frames
      << " --warmup=" << job.warmup << " --iso-step=" << job.iso_step << " --png=" << quote(png)
      << " --json=" << quote(json) << " --depth=" << quote(depth) << " > " << quote(log) << " 2>&1";
  std::filesystem::remove(json);
  std::filesystem::remove(depth);
  const int status = std::system(cmd.str().c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  nlohmann::json j;
  if (std::ifstream f(json); f) {
    try {
      f >> j;
    } catch (const nlohmann::json::exception&) {
      j = nullptr;
    }
  }
  if (code != 0 || !j.is_object() || !j.value("available", false)) {
    row.unavailable = code == 3;
    const std::string said = j.is_object() ? j.value("reason", "") : "";
    row.reason = !said.empty() ? said
                 : code == 3   ? "VTK or a display is unavailable"
                               : "exit status " + std::to_string(code) + ": " + last_line(log);
    return row;
  }
  try {
    row.vtk_version = j.value("vtk_version", "");
    row.renderer = j.value("renderer", "");
    row.min_ms = j.value("min_ms", 0.0);
    row.median_ms = j.value("median_ms", 0.0);
    row.new_iso_ms = j.value("new_iso_min_ms", 0.0);
    row.extract_ms = j.value("extract_ms", 0.0);
    row.triangles = j.value("triangles", std::uint64_t(0));
  } catch (const nlohmann::json::exception& e) {
    row.reason = json + ": " + e.what();
    return row;
  }
  row.available = true;
  if (!std::filesystem::exists(png)) return row;
  const Image<Rgba8> image = read_png(png);
  if (image.width != camera.width || image.height != camera.height) return row;
  Image<float> peer_depth;
  if (std::ifstream f(depth, std::ios::binary); f) {
    Image<float> read(camera.width, camera.height, 0.0f);
    const auto bytes = std::streamsize(read.pixels.size() * sizeof(float));
    if (f.read(reinterpret_cast<char*>(read.pixels.data()), bytes) && f.gcount() == bytes)
      peer_depth = std::move(read);
  }
  const Vec3 sp = volume.geometry().spacing;
  const Agreement a = agreement(image, peer_depth, ours, vc.mirrored, std::min({sp.x, sp.y, sp.z}));
  row.mismatch_share = a.share;
  row.hit_miss = a.hit_miss;
  row.both_hit = a.both_hit;
  row.depth_median_vox = a.depth_median;
  row.depth_p95_vox = a.depth_p95;
  return row;
}

}  // namespace isocast::bench
