// The VTK peers of the suite: scripts/vtk_peer.py renders the same volume,
// isovalues, camera and image size with VTK's GPU ray cast mapper in isosurface mode
// ("raycast") or flying edges plus mesh rendering ("contour"). Optional at run time: a missing
// script, VTK or display gives a row that says why, and the suite goes on.
#pragma once

#include <string>
#include <vector>

#include "isocast/camera.h"
#include "isocast/image.h"
#include "isocast/render.h"
#include "results.h"

namespace isocast::bench {

// Our camera in VTK's image frame, where voxel (i, j, k) is at (i*sx, j*sy, k*sz):
// p_vtk = spacing ⊙ to_index(p_world). `mirrored` when that map is a reflection: the peer's
// image is then our image flipped left to right.
struct VtkCamera {
  Vec3 eye, focal, up;
  bool orthographic = false;
  double view_angle_deg = 0, parallel_scale = 0;
  bool mirrored = false;
};
VtkCamera vtk_camera(const Volume& volume, const Camera& camera);

// The voxels as the peer reads them (x fastest, native little-endian); returns the type name
// it is told. Types the peer does not take (32-bit integers, float64) are written as float32.
std::string write_peer_raw(const Volume& volume, const std::string& path);

struct PeerJob {
  std::string python = "/usr/bin/python3", script, mode;  // mode: raycast or contour
  std::string raw_path, raw_type, work_prefix;  // work_prefix: for its PNG, JSON and depth
  int frames = 3, warmup = 1;
  double iso_step = 0;  // the new isovalue's offset (> 0), as ours is timed with
};

// The new isovalue's offset of the peer comparison: 0.1% of the volume's value range.
double new_iso_step(const Volume& volume);

// Runs the peer and compares its image with our exact one, `ours`: hit where the peer's depth
// is a number (where it gave none: where its PNG is not the black background, as ours renders
// on black), depth along the ray. Fills the peer's part of the row; `available` false with
// `reason` set when it could not run, and `unavailable` too when it never can here (no script;
// exit status 3: no VTK or display). Other exit statuses are failures of this one run.
PeerRow run_peer(const PeerJob& job, const Volume& volume, const Camera& camera,
                 const std::vector<Surface>& surfaces, const Frame& ours);

// The peer's image against ours, pixel by pixel (the peer's mirrored left to right where
// `mirrored`): hit/miss pixels and their share, and where both hit the depth error in
// `voxel` units. `peer_depth` (mm along the ray, NaN where it misses; empty: none) decides the
// peer's hits where given, else its colour. The images must be of the same size.
struct Agreement {
  std::uint64_t hit_miss = 0, both_hit = 0;
  double share = 0, depth_median = -1, depth_p95 = -1;  // < 0: no depth
};
Agreement agreement(const Image<Rgba8>& peer, const Image<float>& peer_depth, const Frame& ours,
                    bool mirrored, double voxel);

}  // namespace isocast::bench
