// Frame sequences for the adaptive n (algorithm.md §3): an orbit, a zoom in and out, an
// isovalue sweep, a volume that changes every frame and a time series played step by step
// (isocast/series.h), each rendered with a fixed n or the controller, with per-frame statistics
// and fidelity against the baseline of the same frame.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isocast/adaptive.h"
#include "isocast/fidelity.h"
#include "isocast/render.h"
#include "isocast/series.h"

namespace isocast {

enum class SequenceKind { Orbit, Zoom, IsoSweep, Animated, Time };
std::optional<SequenceKind> parse_sequence_kind(const std::string& name);
const char* sequence_kind_name(SequenceKind k);

struct SequenceSpec {
  SequenceKind kind = SequenceKind::Orbit;
  int frames = 72;
  CameraParams camera;             // the start; orbit turns azimuth through 360 degrees
  std::vector<Surface> surfaces;   // iso sweep moves surfaces[0] from iso_from to iso_to and back
  double iso_from = 0, iso_to = 0;
  double zoom_max = 3;             // zoom goes 1 -> zoom_max -> 1
  // Animated: the volume of frame i (e.g. a built-in at time i / frames). Others use `volume`.
  std::function<Volume(int frame)> animated_volume;
  const Volume* volume = nullptr;
  // Time: frame i draws step i of the series (i mod its steps when `loop`), read ahead by a
  // StepStream (`stream`; its loop follows `loop`); with `orbit` the camera also turns through
  // 360 degrees over the frames.
  const VolumeSeries* series = nullptr;
  bool loop = false, orbit = false;
  StreamOptions stream;
  // Time: build each step's min-max pyramid on the reading thread (StreamOptions::prepare)
  // rather than in the frame that first draws it.
  bool pyramid_ahead = true;
};

struct SequenceFrame {
  int index = 0;
  double iso = 0, azimuth = 0, zoom = 1;
  FrameStats stats;  // stats.comparison: against the baseline of the same frame, when compared
  // Time: the step drawn and what getting it cost (StreamedStep), the pyramid's build on the
  // reading thread, and the cache's bytes after it (StreamStats::held_bytes, and its limit).
  std::int64_t time_step = -1;
  double read_ms = 0, pyramid_ms = 0, wait_ms = 0;
  bool read_ahead = false;
  std::size_t cache_bytes = 0, cache_limit = 0;
};

struct SequenceOptions {
  int n = 0;  // fixed n >= 1, or 0 for the adaptive controller
  ControllerParams controller;
  bool compare_baseline = true;
  RenderSettings settings;  // step, shading... (method and n are set per frame)
  // Called after each frame with its result and image (for progress and saving frames).
  std::function<void(const SequenceFrame&, const Frame&)> on_frame;
};

// Frame i's camera and surfaces (and its place in the sequence).
struct SequenceStep {
  CameraParams camera;
  std::vector<Surface> surfaces;
};
SequenceStep sequence_step(const SequenceSpec& spec, int i);

std::vector<SequenceFrame> run_sequence(Renderer& renderer, const SequenceSpec& spec,
                                        const SequenceOptions& options);

// Totals over a sequence, for comparing runs with different n.
struct SequenceSummary {
  double time_ms = 0;  // sum of frame times (two-pass, analysis included)
  std::uint64_t samples = 0;
  std::uint64_t voxel_reads = 0;  // FrameStats::voxel_reads(): the exact walk's unit
  std::uint64_t wrong_total = 0, wrong_worst = 0;  // wrong pixels (Fidelity::wrong_pixels)
  std::uint64_t hit_miss_total = 0, hit_miss_worst = 0;
  double mean_n = 0;
};
SequenceSummary summarize(const std::vector<SequenceFrame>& frames);

// CSV with a header line, one row a frame.
std::string sequence_csv(const std::vector<SequenceFrame>& frames);

// JSON: the sequence (`kind`, `n` as given: a number or "auto"), its summary and every frame's
// stats (the `--stats` object with frame, iso, azimuth, zoom).
std::string sequence_json(const std::vector<SequenceFrame>& frames, const std::string& kind,
                          const std::string& n);

}  // namespace isocast
