// Each subcommand of the `isocast` CLI lives in its own file and registers itself here.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace isocast::cli {

// Adds the subcommand to `app`; the returned action runs when that subcommand was chosen.
using Action = std::function<int()>;
Action add_render_command(CLI::App& app);
Action add_info_command(CLI::App& app);
Action add_sequence_command(CLI::App& app);
Action add_bench_command(CLI::App& app);
Action add_view_command(CLI::App& app);

}  // namespace isocast::cli
