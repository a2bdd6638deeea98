// Volumes that change over time: the steps of a 4-D file, a series of 3-D files or a moving
// built-in, read a step at a time (VolumeSeries), and played through a bounded cache that reads
// the next steps on a thread of its own while the current one is drawn (StepStream).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "isocast/io.h"
#include "isocast/volume.h"

namespace isocast {

class VoxelPool;  // core/voxel_pool.h

// Steps a moving built-in (metaballs, balloon) is cut into when no count is given.
inline constexpr int kDefaultBuiltinSteps = 20;

class VolumeSeries {
 public:
  VolumeSeries() = default;

  // `spec` is a volume file (3-D: one step; a 4-D NIfTI or NRRD, or a DICOM series whose images
  // carry temporal positions: its steps), a pattern with * ? or [...] in the file name
  // ("phase_*.nrrd"), or a folder of volume files of one format (a folder without any is a
  // DICOM series). The files of a pattern or folder are 3-D, in natural order (t2 before t10),
  // and each must share the first's dimensions, spacing and orientation: an InputError names
  // the one that differs. Headers only are read here; load() reads voxels.
  static VolumeSeries open(const std::string& spec, const LoadOptions& options = {});
  // The steps of make(t) for t in 0..steps-1, each a volume of `header`'s grid (a built-in over
  // its period, the 3-D arrays of a 4-D one): load() checks that each is.
  static VolumeSeries generated(std::string source, VolumeHeader header, std::int64_t steps,
                                std::function<Volume(std::int64_t)> make);

  std::int64_t steps() const { return count_; }
  const VolumeHeader& header() const { return header_; }  // every step's grid (time_steps: all)
  const std::string& source() const { return source_; }
  // Where step t comes from, for messages and tables: "phase_3.nrrd", "scan.nii.gz step 3".
  std::string step_source(std::int64_t t) const;

  // Step t's voxels, read now. InputError for a step out of range (naming the steps there are)
  // and for a file whose grid is not the first's.
  Volume load(std::int64_t t) const;

 private:
  struct Step {
    std::string file;
    std::int64_t index = 0;  // the step in its file
  };
  std::string source_;
  VolumeHeader header_;
  LoadOptions options_;
  std::vector<Step> steps_;  // of files; empty for generated steps
  std::int64_t count_ = 0;
  std::function<Volume(std::int64_t)> make_;
  // A DICOM series' first step, read whole for its header (the geometry comes from the sorted
  // slices), handed out by the first load(0) instead of being read twice.
  mutable Volume first_;
};

// A built-in (builtin.h) cut into `steps` steps of time t / steps; one step for a still one.
VolumeSeries builtin_series(const std::string& name, int size, int steps = kDefaultBuiltinSteps);

// Natural order of names: digit runs compare as numbers ("t2" < "t10"), the rest as bytes.
bool natural_less(const std::string& a, const std::string& b);

// Throws, naming the steps there are, unless 0 <= t < series.steps().
void check_time_step(const VolumeSeries& series, std::int64_t t);

struct StreamOptions {
  // Bytes of voxels the cache may hold, the step being read included (0: the machine's memory).
  std::size_t memory_limit = 0;
  int read_ahead = 2;  // steps read ahead of the one asked for
  bool loop = false;   // reading ahead past the last step goes on from the first
  // Run on the reading thread after each read, before the step is handed out: e.g. building the
  // min-max pyramid into the volume's cache, so that the frame that draws it finds it there.
  std::function<void(const Volume&)> prepare;
};

// A step as handed out: its voxels and what getting it cost.
struct StreamedStep {
  std::int64_t step = 0;
  Volume volume;
  double read_ms = 0;     // reading it (on the reading thread, or here when it was not ahead)
  double prepare_ms = 0;  // StreamOptions::prepare on it
  double wait_ms = 0;     // how long get() waited for it: 0 when it had been read ahead
  bool read_ahead = false;
};

// What the cache did, counted: it never holds more than limit_bytes.
struct StreamStats {
  std::size_t limit_bytes = 0, step_bytes = 0;
  // Voxels held (and being read), with the buffers kept for reuse, now and at most.
  std::size_t held_bytes = 0, peak_bytes = 0;
  int peak_steps = 0;
  std::uint64_t reads = 0, hits = 0, evictions = 0;
  std::uint64_t reused = 0;  // reads into the buffer of a step dropped before (no page faults)
};

// Played in order, a step behind the one asked for is not wanted again: unless the whole series
// fits in the limit and plays in a loop (then a second pass reads nothing), such steps are
// dropped when another is asked for, and their buffers (VoxelPool, up to 2 that the limit has
// room for beside the steps read ahead) take the next steps' voxels without page faults.
class StepStream {
 public:
  // Keeps a copy of `series` (its steps, not voxels). Throws InputError before any read when
  // one step's voxels are over the limit, naming it.
  StepStream(const VolumeSeries& series, StreamOptions options);
  ~StepStream();
  StepStream(const StepStream&) = delete;
  StepStream& operator=(const StepStream&) = delete;

  // Step t, waiting for the reading thread if it is not there yet; then reads ahead of t. Its
  // read's InputError is thrown here. The step stays held until another is asked for.
  StreamedStep get(std::int64_t t);
  // Step t's voxels if they have been read (without waiting, reading or counting a hit), for a
  // renderer to upload ahead of the frame that draws it (Renderer::prefetch).
  std::optional<Volume> ready(std::int64_t t) const;
  StreamStats stats() const;

 private:
  struct Entry {
    bool ready = false;
    StreamedStep step;
    std::exception_ptr error;
    std::uint64_t used = 0;  // when it was last wanted, for eviction
  };
  void run();
  std::vector<std::int64_t> wanted_after(std::int64_t t) const;
  // Frees kept buffers, then evicts ready steps wanted after `next`, or not at all, until it
  // fits; false if it cannot.
  bool make_room(std::int64_t next);
  std::size_t kept_bytes() const;
  // Lets the pool keep only the buffers the limit has room for beside the held steps and
  // `extra` bytes.
  void fit_pool(std::size_t extra = 0);

  const VolumeSeries series_;  // a copy, so that the caller may let its own go
  StreamOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::int64_t, Entry> entries_;
  std::vector<std::int64_t> wanted_;  // the step asked for last, then the steps to read ahead
  std::uint64_t clock_ = 0;
  StreamStats stats_;
  bool keep_all_ = false;  // the whole series fits and loops: nothing is dropped
  std::shared_ptr<VoxelPool> pool_;  // the buffers of dropped steps, for the reading thread
  bool stop_ = false;
  std::thread reader_;
};

}  // namespace isocast
