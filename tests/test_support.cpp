#include "test_support.h"

#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace isocast::test {

std::string temp_path(const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("isocast_tests_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return (dir / name).string();
}

std::string data_dir() {
  if (const char* env = std::getenv("ISOCAST_DATA_DIR")) return env;
  return std::string(ISOCAST_SOURCE_DIR) + "/data";
}

}  // namespace isocast::test
