// isocast: direct isosurface rendering from volume data. Exit status: 0 success, 2 bad input
// (a file, an option, a resource limit), 1 an internal error.
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "commands.h"
#include "isocast/error.h"
#include "option_checks.h"

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "isocast: error: %s\n", message.c_str());
  return 2;
}

}  // namespace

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
    if (!known)
      return fail("unknown command '" + std::string(argv[1]) + "'; the commands are " + names);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(isocast::cli::parse_error_text(app, e));
  } catch (const isocast::InputError& e) {  // from the options' range checks (option_checks.h)
    return fail(e.what());
  }
  try {
    for (auto& [sub, act] : actions)
      if (sub->parsed()) return act();
  } catch (const isocast::InputError& e) {
    return fail(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isocast: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
