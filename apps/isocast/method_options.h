// Command-line options of the algorithm that render, sequence, view and bench share: how the
// rays skip empty space and whether two-pass certifies its starts.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "isocast/render.h"

namespace isocast::cli {

struct MethodOptions {
  std::string intersect = intersect_name(RenderSettings{}.intersect);
  std::string skip = skip_mode_name(RenderSettings{}.skip);
  std::string skip_cells;  // "" : the library's default
  std::string skip_voxels = RenderSettings{}.skip_voxels ? "on" : "off";
  std::string certify = RenderSettings{}.certify ? "on" : "off";
};

// Adds --intersect exact|sampled, --skip minmax|none, --skip-voxels, --skip-cells S0,S1,... and --certify on|off to `app`, writing into `options` (which must
// outlive the parse).
void add_method_options(CLI::App& app, MethodOptions& options);

// Sets what the options name in `settings`; InputError for cell sides that are not numbers.
void apply_method_options(const MethodOptions& options, RenderSettings& settings);

}  // namespace isocast::cli
