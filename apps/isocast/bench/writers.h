// The suite's outputs from one Results: CSV, JSON, the Markdown tables (the paper's Table 1
// with the fidelity beside it, scaling, peers, targets) and the results page.
#pragma once

#include <string>
#include <vector>

#include "results.h"

namespace isocast::bench {

std::string rows_csv(const Results& r);     // one row per configuration
std::string scaling_csv(const Results& r);  // one row per scaling point
std::string peers_csv(const Results& r);    // one row per peer run
std::string results_json(const Results& r);

// The targets, from the auto rows at the largest image size of each backend.
struct Targets {
  std::string backend, size;
  double mean_auto_accel = 0;  // mean over models of auto's time acceleration (mean over views)
  int models = 0;
  bool accel_met = false;
  // Against the exact method to beat: auto over the skipping baseline (target 1.5x), and the
  // skipping baseline over the plain one; the worst wrong-pixel count of any certified row.
  double mean_auto_over_skipping = 0, mean_skipping_accel = 0;
  std::uint64_t certified_wrong_pixels = 0;
  // Exact against sampled (issue 22), each the mean over models of the time ratio: sampled
  // certified auto / exact auto (target 1.3x, and no model under 1), the sampled plain baseline
  // / exact auto (target 6x); `exact_slower` lists the models where exact auto is the slower.
  double exact_over_sampled_auto = 0, exact_over_sampled_baseline = 0;
  std::string exact_slower;
  // Faster than VTK's ray cast isosurface on every model: "met", "not met" or why unknown.
  std::string vtk;
};
std::vector<Targets> targets(const Results& r);

std::string table1_markdown(const Results& r);  // Table 1, fidelity, samples, auto, targets
std::string scaling_markdown(const Results& r);
std::string peers_markdown(const Results& r);

// docs/results.md: machine, backends and renderers, date, command, every table, and the figures
// (paths relative to the page).
struct PageFigures {
  std::vector<std::string> plots, sheets;
  std::string prefix;  // the run's prefix of the file names ("full_")
};
std::string results_page(const Results& r, const PageFigures& figures);

}  // namespace isocast::bench
