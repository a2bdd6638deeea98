// Runs a manifest: for each model, backend, image size and view the baseline, two-pass
// at each n and the adaptive controller, with repetitions, fidelity and efficiency against the
// limit (algorithm.md §5); then an image sheet per model, the scaling study and the peers.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "manifest.h"
#include "results.h"

namespace isocast::bench {

struct RunOptions {
  std::string out_dir;                 // sheets/ and peers/ go here
  std::vector<std::string> only;       // model names to run; empty: all
  std::optional<std::string> backend;  // replaces the manifest's backends
  std::optional<bool> peers;           // replaces the manifest's peers.enabled
  std::optional<int> threads;
  bool scaling = true;
  std::string peer_script = "scripts/vtk_peer.py", python = "/usr/bin/python3";
  std::string command;  // recorded in the results
};

// Steps the run will take (configurations, sheets, scaling points, peer runs), for --dry-run.
struct Plan {
  int steps = 0, renders = 0;
  std::vector<std::string> lines;  // one per model: what it runs
};
Plan plan_suite(const Manifest& manifest, const RunOptions& options);

Results run_suite(const Manifest& manifest, const RunOptions& options);

// "transparent head" -> "transparent-head": for file names.
std::string slug(const std::string& name);

}  // namespace isocast::bench
