// Where and when a benchmark ran, for its results page.
#pragma once

#include <string>

#include "isocast/render.h"

namespace isocast::bench {

// "Intel(R) Xeon(R) ... , 2 hardware threads, 24.0 GiB, Debian GNU/Linux 12 (bookworm)", from
// /proc/cpuinfo, the thread count, /proc/meminfo and /etc/os-release.
std::string describe_machine();
std::string utc_now();  // "2026-12-14 10:44 UTC"
// What rendered a frame: "cpu, 2 threads" or the GL renderer string.
std::string renderer_description(const FrameStats& stats);

}  // namespace isocast::bench
