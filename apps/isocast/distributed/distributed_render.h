// `isocast render --distributed`, run by mpirun: every rank reads (or makes) only its brick of
// the volume, draws its part of the rays with the CPU backend's certified two-pass and
// skipping, and the parts are composited by direct send; rank 0 writes the image, the depth
// and the statistics of every rank (docs/design.md, "Distributed rendering").
#pragma once

#include <string>

#include "isocast/camera.h"
#include "isocast/io.h"
#include "isocast/render.h"

namespace isocast::cli {

struct DistributedJob {
  std::string volume_spec;   // a file or builtin:NAME
  int builtin_size = 128;    // up to kMaxBuiltinBrickedSize
  LoadOptions load;
  RenderSettings settings;   // surfaces empty: the built-in's own
  CameraParams camera;
  bool n_auto = true;        // each rank's adaptive n settles on its own part
  bool choose_method = true; // ... and may take the skipping baseline (no --method given)
  int auto_frames = 8;
  CpuOptions cpu;
  std::string out, depth, stats;
};

// Whether this build has MPI (else run_distributed throws InputError saying so).
bool have_mpi();
// Runs the job on this rank; the exit status (0) or InputError, the same on every rank.
int run_distributed(const DistributedJob& job);

}  // namespace isocast::cli
