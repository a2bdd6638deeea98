// isocast: direct isosurface rendering from volume data. Exit status: 0 success, 2 bad input
// (a file, an option, a resource limit), 1 an internal error.
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "commands.h"
#include "isocast/error.h"

int main(int argc, char** argv) {
  CLI::App app{"isocast: fast, exact isosurface ray casting straight from volume data", "isocast"};
  app.require_subcommand(1);
  std::map<CLI::App*, isocast::cli::Action> actions;
  auto add = [&](isocast::cli::Action (*make)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    isocast::cli::Action act = make(app);
    actions[app.get_subcommands({})[before]] = std::move(act);
  };
  add(isocast::cli::add_render_command);
  add(isocast::cli::add_info_command);
  add(isocast::cli::add_sequence_command);
  add(isocast::cli::add_bench_command);
  add(isocast::cli::add_view_command);
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known |= sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "isocast: unknown command '%s'; the commands are %s\n", argv[1],
                   names.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (auto& [sub, act] : actions)
      if (sub->parsed()) return act();
  } catch (const isocast::InputError& e) {
    std::fprintf(stderr, "isocast: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isocast: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
