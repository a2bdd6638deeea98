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
  std::vector<int> auto_history;  // auto: the n of each settling frame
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
  double baseline_ms = 0, twopass_ms = 0;
  // voxel reads (FrameStats::voxel_reads)
  std::uint64_t baseline_reads = 0, twopass_reads = 0, pass1_reads = 0, pass2_reads = 0;
  std::uint64_t hit_miss = 0;
};

// One peer run (scripts/vtk_peer.py) beside our own render of the same model, view and size.
struct PeerRow {
  std::string model, view, mode;
  int width = 0, height = 0;
  bool available = false;
  bool unavailable = false;  // no script, VTK or display here: later peer runs are skipped
  std::string reason, vtk_version, renderer;
  double min_ms = 0, median_ms = 0, extract_ms = 0;
  std::uint64_t triangles = 0;
  double mismatch_share = -1;  // hit/miss against our baseline; < 0: not compared
  double ours_auto_ms = 0, ours_baseline_ms = 0;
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
