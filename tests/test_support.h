// Small helpers shared by the tests.
#pragma once

#include <string>

namespace isocast::test {

// A path for a scratch file, in a folder of this test binary's own (created on first use).
std::string temp_path(const std::string& name);

// Runs the built `isocast` binary with `args` (already quoted as a shell would need).
struct CliResult {
  int status = -1;  // exit status, -1 when it did not exit normally
  std::string out, err;
};
CliResult run_cli(const std::string& args);

// Where the sample data lives: $ISOCAST_DATA_DIR, else <source>/data.
std::string data_dir();

}  // namespace isocast::test
