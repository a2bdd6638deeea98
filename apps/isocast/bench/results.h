// What one `isocast bench` run measured (algorithm.md §5): a row per configuration, the scaling
// study and the peers, with the machine and the command, for the writers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "isocast/fidelity.h"
#include "isocast/render.h"

namespace isocast::bench {

// Time over the timed renders of one configuration (FrameStats::time_ms).
struct Timing {
  std::vector<double> ms;
  double min_ms = 0, median_ms = 0;
};
Timing make_timing(std::vector<double> ms);

// One configuration: the baseline, two-pass at a fixed n, or the adaptive controller ("auto",
// its settled n in `n`), against the baseline of the same model, backend, size and view.
struct Row {
  std::string model, paper, backend, renderer, view;
  int width = 0, height = 0;
  // "baseline" (the plain ray caster: every voxel cell, exact, the reference), "skipping" (the
  // baseline with the min-max pyramid), "twopass" (certified, skipping), "auto" (the same,
  // adaptive n), "paper" (the paper's method: sampled, adaptive n, uncertified, no skipping),
  // "sampled baseline" (the paper's reference: the plain ray caster sampling every half voxel)
  // or "sampled auto" (certified auto, sampled)
  std::string method;
  int n = 0;                      // 0 for the baseline
  // The adaptive rows: the method the controller settled on and that was measured, "baseline"
  // (the skipping baseline, n 0) or "twopass"; empty for the fixed configurations.
  std::string chosen;
  std::vector<int> auto_history;  // auto: the n of each settling frame (0: a baseline frame)
  Timing time;
  FrameStats stats;                  // the counting render: samples by pass and class
  std::uint64_t covered_pixels = 0;  // the baseline's hit pixels
  // algorithm.md §5, in voxel reads (FrameStats::voxel_reads, one unit for both intersections):
  // the least any ray caster reads is a voxel cell's 8 voxels and the gradient's 24 more per
  // covered pixel.
  double limit_reads = 0, efficiency = 0;                         // efficiency: reads / limit
  double accel_time = 0, accel_time_median = 0, accel_reads = 0;  // baseline / this
  double skip_accel_time = 0, skip_accel_reads = 0;               // skipping baseline / this
  Fidelity fidelity;  // against the baseline (the baseline row: against itself)
};

// Cost against image or volume size.
struct ScalingRow {
  std::string axis;  // "image" or "volume"
  std::string model, backend;
  int width = 0, height = 0;
  std::int64_t dims[3] = {0, 0, 0};
  int n = 0;
  std::uint64_t covered_pixels = 0;
  // Frame times without the min-max pyramid's build; pyramid_ms is the build itself, on the
  // first frame that needed it (0 when the volume had it already: the image axis).
  double baseline_ms = 0, twopass_ms = 0, pyramid_ms = 0;
  // voxel reads (FrameStats::voxel_reads)
  std::uint64_t baseline_reads = 0, twopass_reads = 0, pass1_reads = 0, pass2_reads = 0;
  std::uint64_t hit_miss = 0;
};

// One peer run (scripts/vtk_peer.py) beside our own render of the same model, view and size:
// VTK's ray cast against our GL backend (the same GL driver), flying edges against our CPU.
struct PeerRow {
  std::string model, view, mode;
  int width = 0, height = 0;
  bool available = false;
  bool unavailable = false;  // no script, VTK or display here: later peer runs are skipped
  std::string reason, vtk_version, renderer;
  // VTK: a frame at a fixed isovalue, and at a new isovalue every frame (raycast: the frame
  // with the new value; contour: flying edges again, then the frame that uploads the mesh).
  double min_ms = 0, median_ms = 0, new_iso_ms = 0, extract_ms = 0;
  std::uint64_t triangles = 0;
  // Against our exact image (the plain baseline): pixels where one hits and the other misses,
  // and where both hit the depth error in voxels (the smallest spacing) along the ray.
  double mismatch_share = -1;  // < 0: not compared (the sizes differ)
  std::uint64_t hit_miss = 0, both_hit = 0;
  double depth_median_vox = -1, depth_p95_vox = -1;  // < 0: no depth from the peer
  // Ours: the backend and the default (auto) on it, what it settled on ("twopass n=5",
  // "baseline"), its frame at a fixed isovalue and at a new isovalue every frame; not measured
  // (empty, 0) where the peer is unavailable.
  std::string ours_backend, ours_method;
  double ours_ms = 0, ours_new_iso_ms = 0;
};

struct Results {
  std::string manifest, manifest_name, command, date, machine;
  std::vector<std::string> renderers;  // backend: renderer, one per backend run
  std::vector<Row> rows;
  std::vector<ScalingRow> scaling;
  std::vector<PeerRow> peers;
  std::vector<std::string> skipped;  // models not run, and why
  std::vector<std::string> sheets;   // image sheet files, one per model
  std::vector<int> sheet_n;          // the n of the sheets' difference images
  double wall_s = 0;
};

}  // namespace isocast::bench
