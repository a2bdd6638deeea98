// The benchmark suite's manifest (bench/manifests/*.json): the models, views, image
// sizes, n, repetitions and backends that `isocast bench` runs, the scaling study and the peers.
// A user adds a model by adding an entry (a file of any format the readers take, a raw file
// with its `raw` block, or builtin:NAME). A bad manifest throws InputError naming the file and
// the key, e.g. "quick.json: models[2].surfaces[0].value: expected a number".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "isocast/camera.h"
#include "isocast/io.h"
#include "isocast/render.h"

namespace isocast::bench {

struct ImageSize {
  int width = 0, height = 0;
  std::string text() const;  // "WxH"
  friend bool operator==(const ImageSize&, const ImageSize&) = default;
};

struct ViewSpec {
  std::string name;     // e.g. "anterior", "oblique"
  CameraParams camera;  // azimuth, elevation, zoom, fov, ortho (the size is set per run)
};

struct ModelSpec {
  std::string name;   // the suite's name, e.g. "head"
  std::string paper;  // the paper's model it stands in for (Table 1's row label)
  std::string file;   // a volume file or builtin:NAME
  int builtin_size = 128;
  std::optional<RawOptions> raw;  // set: `file` is headerless raw voxels
  std::vector<Surface> surfaces;
  std::vector<ViewSpec> views;  // the manifest's views unless the model gives its own
  double zoom = 1;              // multiplies every view's zoom (e.g. "near" and "far")
  bool optional = false;        // a missing file skips the model with a message
};

// Cost against image size and against volume size for one model: baseline
// and two-pass at `n`, each image size on the original volume, then the volume resampled to
// N^3 for each N at `volume_image_size`.
struct ScalingSpec {
  std::string model;  // a model of the manifest
  int n = 5;
  std::vector<ImageSize> image_sizes;
  std::vector<ImageSize> gpu_image_sizes;  // added on a GL backend that is not llvmpipe
  std::vector<int> volume_sizes;
  ImageSize volume_image_size{512, 512};
  int reps = 1;
};

// The VTK peers (scripts/vtk_peer.py): optional at run time, skipped with a message when the
// script, VTK or a display is missing.
struct PeerSpec {
  bool enabled = false;
  std::vector<std::string> modes{"raycast", "contour"};
  std::vector<ImageSize> sizes;  // empty: every size of the run
  int frames = 3, warmup = 1;
};

struct Manifest {
  std::string path, name;
  std::vector<std::string> backends{"cpu"};
  std::vector<ImageSize> sizes;
  std::vector<int> n;  // fixed n to run, each in 1..64
  bool n_auto = true;  // also the adaptive controller (AdaptiveRenderer::settle)
  int auto_frames = 8;
  int reps = 3;    // timed renders per configuration (min and median)
  int warmup = 1;  // untimed renders first (the first counts samples); 0: it is timed too
  int threads = 0;
  int refine_iterations = 6;
  std::vector<ViewSpec> views;
  std::vector<ModelSpec> models;
  std::vector<int> sheet_n{2, 5, 10};  // the sheet's difference images (Fig. 6); empty: none
  ImageSize sheet_size{384, 384};
  std::optional<ScalingSpec> scaling;
  PeerSpec peers;
};

// A model's views: its own, or the manifest's.
const std::vector<ViewSpec>& views_of(const Manifest& m, const ModelSpec& model);
// The camera of a model's view at an image size (the model's zoom applied).
Camera camera_for(const Volume& v, const ViewSpec& view, const ModelSpec& model, ImageSize size);
// The model's volume: its file (with its raw options) or its built-in.
Volume load_model(const ModelSpec& m);

// Reads and checks a manifest. Throws InputError naming `path` and the offending key.
Manifest load_manifest(const std::string& path);
// The same from text already read (`path` names it in messages).
Manifest parse_manifest(const std::string& text, const std::string& path);

}  // namespace isocast::bench
