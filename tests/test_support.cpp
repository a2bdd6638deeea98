#include "test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace isocast::test {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// The scratch folder lives as long as the test process: ctest starts one process per test, so
// folders left behind would pile up by the hundred on every run. ISOCAST_KEEP_TEST_FILES keeps it
// for a look at what a failing test wrote.
struct ScratchDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("isocast_tests_" + std::to_string(::getpid()));
  ScratchDir() { std::filesystem::create_directories(path); }
  ~ScratchDir() {
    std::error_code ignored;
    if (!std::getenv("ISOCAST_KEEP_TEST_FILES")) std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

std::string temp_path(const std::string& name) {
  static const ScratchDir dir;
  return (dir.path / name).string();
}

CliResult run_cli(const std::string& args, const std::string& prefix) {
  static int calls = 0;
  const std::string tag = std::to_string(++calls);
  const std::string out = temp_path("cli" + tag + ".out"), err = temp_path("cli" + tag + ".err");
  const std::string command = prefix + (prefix.empty() ? "" : " ") + "\"" + ISOCAST_CLI + "\" " +
                              args + " >\"" + out + "\" 2>\"" + err + "\"";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

bool has_script() {
  return std::system("command -v script >/dev/null 2>&1") == 0;
}

CliResult run_cli_on_terminal(const std::string& args) {
  if (!has_script()) return {127, "", ""};
  static int calls = 0;
  const std::string tag = std::to_string(++calls);
  const std::string sh = temp_path("tty" + tag + ".sh"), out = temp_path("tty" + tag + ".out"),
                    term = temp_path("tty" + tag + ".term");
  // A script file keeps the arguments' own quoting out of script's -c string.
  std::ofstream(sh) << "exec \"" << ISOCAST_CLI << "\" " << args << " >\"" << out << "\"\n";
  const std::string command =
      "script -qec 'sh \"" + sh + "\"' /dev/null >\"" + term + "\" 2>&1 </dev/null";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(term)};
}

std::string data_dir() {
  if (const char* env = std::getenv("ISOCAST_DATA_DIR")) return env;
  return std::string(ISOCAST_SOURCE_DIR) + "/data";
}

}  // namespace isocast::test
