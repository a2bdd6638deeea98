// Small helpers shared by the tests.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "isocast/camera.h"
#include "isocast/io.h"
#include "isocast/render.h"

namespace isocast::test {

// A path for a scratch file, in a folder of this test process's own (created on first use,
// removed when the process exits unless ISOCAST_KEEP_TEST_FILES is set).
std::string temp_path(const std::string& name);

// Runs the built `isocast` binary with `args` (already quoted as a shell would need), under
// `prefix` when given (a command that runs another, e.g. "xvfb-run -a").
struct CliResult {
  int status = -1;  // exit status, -1 when it did not exit normally
  std::string out, err;
};
CliResult run_cli(const std::string& args, const std::string& prefix = "");
// The same with stderr on a pseudo-terminal (util-linux's script(1)), as a user at a terminal
// sees it: `err` holds what the terminal got (stderr, with "\r\n" line ends), `out` stdout,
// which goes to a file. Status 127 when script(1) is missing (has_script()).
CliResult run_cli_on_terminal(const std::string& args);
bool has_script();

// An orbit camera at azimuth `az`, elevation `el` (degrees), size x size pixels.
inline CameraParams view(double az, double el, int size, bool ortho = false, double zoom = 1) {
  CameraParams p;
  p.azimuth_deg = az;
  p.elevation_deg = el;
  p.width = p.height = size;
  p.orthographic = ortho;
  p.zoom = zoom;
  return p;
}

// Where the sample data lives: $ISOCAST_DATA_DIR, else <source>/data.
std::string data_dir();

// The real scans the exactness tests render, each with its surfaces: the CT head's skin over
// bone and its bone alone, the MRI brain, the AAL atlas (files relative to data_dir()).
struct SampleScan {
  std::string file;
  std::vector<Surface> surfaces;
};
inline std::vector<SampleScan> sample_scans() {
  const Rgba skin{0.91f, 0.77f, 0.66f, 0.3f}, bone{0.95f, 0.94f, 0.9f, 1};
  return {{"/ct/cranium.nrrd", {{-400, skin}, {400, bone}}},
          {"/ct/cranium.nrrd", {{400, bone}}},
          {"/mri/ch2better.nii.gz", {{60, bone}}},
          {"/mri/aal.nii.gz", {{1, bone}}}};
}
// Calls f(volume, scan) for each sample scan that is present; returns how many were.
template <class F>
int for_each_sample_scan(F f) {
  int found = 0;
  for (const SampleScan& s : sample_scans()) {
    const std::string path = data_dir() + s.file;
    if (!std::ifstream(path)) continue;
    ++found;
    f(load_volume(path), s);
  }
  return found;
}

}  // namespace isocast::test
