#include "machine.h"

#include <ctime>
#include <fstream>
#include <thread>

#include "isocast/io.h"

namespace isocast::bench {
namespace {

// The value of the first line of `path` that starts with `key`, after the separator.
std::string field(const std::string& path, const std::string& key, char separator) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind(key, 0) != 0) continue;
    const auto at = line.find(separator);
    if (at == std::string::npos) continue;
    std::string v = line.substr(at + 1);
    v.erase(0, v.find_first_not_of(" \t\""));
    while (!v.empty() && (v.back() == '"' || v.back() == ' ')) v.pop_back();
    return v;
  }
  return "";
}

}  // namespace

std::string describe_machine() {
  std::string cpu = field("/proc/cpuinfo", "model name", ':');
  if (cpu.empty()) cpu = "unknown CPU";
  char mem[32];
  std::snprintf(mem, sizeof mem, "%.1f GiB", double(default_memory_limit()) / (1ull << 30));
  std::string os = field("/etc/os-release", "PRETTY_NAME", '=');
  return cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads, " +
         mem + (os.empty() ? "" : ", " + os);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

std::string renderer_description(const FrameStats& s) {
  return s.backend == Backend::Cpu ? "cpu, " + std::to_string(s.threads) + " threads" : s.renderer;
}

}  // namespace isocast::bench
