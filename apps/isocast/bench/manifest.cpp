// Manifest parsing: every key is checked for its type and range, unknown keys are refused (a
// typo must not silently fall back to a default), and each message names file and key.
#include "manifest.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../volume_source.h"
#include "isocast/error.h"

namespace isocast::bench {
namespace {

using Json = nlohmann::json;

// A JSON value with its place in the file, for messages.
class Node {
 public:
  Node(const Json& j, std::string file, std::string key)
      : j_(j), file_(std::move(file)), key_(std::move(key)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_ + ": " + (key_.empty() ? "" : key_ + ": ") + what);
  }
  const Json& json() const { return j_; }
  bool has(const char* k) const { return j_.contains(k); }
  Node operator[](const char* k) const {
    return Node(j_.at(k), file_, key_.empty() ? k : key_ + "." + k);
  }
  Node operator[](std::size_t i) const {
    return Node(j_.at(i), file_, key_ + "[" + std::to_string(i) + "]");
  }

  void object(std::initializer_list<const char*> known) const {
    if (!j_.is_object()) fail("expected an object");
    for (const auto& item : j_.items()) {
      const std::string& k = item.key();
      const Json& v = item.value();
      if (std::find_if(known.begin(), known.end(), [&](const char* n) { return k == n; }) ==
          known.end()) {
        std::string names;
        for (const char* n : known) names += std::string(names.empty() ? "" : ", ") + n;
        Node(v, file_, key_.empty() ? k : key_ + "." + k)
            .fail("unknown key (known: " + names + ")");
      }
    }
  }
  std::size_t array(bool allow_empty = false) const {
    if (!j_.is_array()) fail("expected an array");
    if (!allow_empty && j_.empty()) fail("must not be empty");
    return j_.size();
  }
  double number() const {
    if (!j_.is_number()) fail("expected a number");
    return j_.get<double>();
  }
  int integer(int lo, int hi) const {
    if (!j_.is_number_integer()) fail("expected an integer");
    const auto v = j_.get<long long>();
    if (v < lo || v > hi)
      fail("must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", not " +
           std::to_string(v));
    return int(v);
  }
  std::string string() const {
    if (!j_.is_string()) fail("expected a string");
    return j_.get<std::string>();
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail("expected true or false");
    return j_.get<bool>();
  }
  // Calls f on the bad value's own message, re-thrown under this key.
  template <class F>
  auto checked(F&& f) const {
    try {
      return f();
    } catch (const InputError& e) {
      fail(e.what());
    }
  }

 private:
  const Json& j_;
  std::string file_, key_;
};

ImageSize parse_size(const Node& n) {
  ImageSize s;
  n.checked([&] {
    cli::parse_size(n.string(), s.width, s.height);
    return 0;
  });
  return s;
}

// Each element of array `n`, parsed by `parse`.
template <class Parse>
auto parse_each(const Node& n, Parse parse) {
  std::vector<decltype(parse(n))> out;
  for (std::size_t i = 0, c = n.array(); i < c; ++i) out.push_back(parse(n[i]));
  return out;
}

ViewSpec parse_view(const Node& n) {
  n.object({"name", "view", "azimuth", "elevation", "zoom", "fov", "ortho"});
  ViewSpec v;
  if (n.has("view")) {
    const std::string preset = n["view"].string();
    if (!parse_view_preset(preset))
      n["view"].fail("'" + preset +
                     "' is not a view (anterior, posterior, left, right, superior, inferior)");
    v.name = preset;
    cli::apply_view(v.camera, preset);
  }
  if (n.has("azimuth")) v.camera.azimuth_deg += n["azimuth"].number();
  if (n.has("elevation")) {
    v.camera.elevation_deg += n["elevation"].number();
    if (std::abs(v.camera.elevation_deg) > 90) n["elevation"].fail("elevation must be in -90..90");
  }
  if (n.has("zoom")) {
    v.camera.zoom = n["zoom"].number();
    if (!(v.camera.zoom > 0)) n["zoom"].fail("must be positive");
  }
  if (n.has("fov")) {
    v.camera.fov_deg = n["fov"].number();
    if (!(v.camera.fov_deg >= 1 && v.camera.fov_deg <= 170)) n["fov"].fail("must be in 1..170");
  }
  if (n.has("ortho")) v.camera.orthographic = n["ortho"].boolean();
  if (n.has("name")) v.name = n["name"].string();
  if (v.name.empty()) n.fail("a view needs a name or a view preset");
  return v;
}

Surface parse_surface(const Node& n) {
  n.object({"value", "color", "alpha"});
  if (!n.has("value")) n.fail("a surface needs a value");
  Surface s;
  s.value = n["value"].number();
  if (n.has("color"))
    s.color = n["color"].checked([&] { return cli::parse_rgb(n["color"].string(), "color"); });
  if (n.has("alpha")) {
    const double a = n["alpha"].number();
    if (!(a > 0 && a <= 1)) n["alpha"].fail("opacity must be in (0, 1]");
    s.color.a = float(a);
  }
  return s;
}

RawOptions parse_raw(const Node& n) {
  n.object({"dims", "type", "spacing", "endian", "skip"});
  RawOptions r;
  if (!n.has("dims")) n.fail("a raw volume needs dims [X, Y, Z]");
  const Node dims = n["dims"];
  if (dims.array() != 3) dims.fail("expected three dimensions");
  for (int a = 0; a < 3; ++a) r.dims[a] = dims[a].integer(1, 1 << 20);
  if (n.has("type")) {
    const std::string t = n["type"].string();
    bool found = false;
    for (ScalarType st :
         {ScalarType::UInt8, ScalarType::Int8, ScalarType::UInt16, ScalarType::Int16,
          ScalarType::UInt32, ScalarType::Int32, ScalarType::Float32, ScalarType::Float64})
      if (t == scalar_name(st)) r.type = st, found = true;
    if (!found) n["type"].fail("'" + t + "' is not a scalar type (uint8, int16, float32, ...)");
  }
  if (n.has("spacing")) {
    const Node sp = n["spacing"];
    if (sp.array() != 3) sp.fail("expected three spacings");
    for (int a = 0; a < 3; ++a) {
      r.spacing[a] = sp[a].number();
      if (!(r.spacing[a] > 0)) sp[a].fail("must be positive");
    }
  }
  if (n.has("endian")) {
    const std::string e = n["endian"].string();
    if (e != "little" && e != "big") n["endian"].fail("must be little or big");
    r.big_endian = e == "big";
  }
  if (n.has("skip")) r.header_bytes = std::size_t(n["skip"].integer(0, 1 << 30));
  return r;
}

ModelSpec parse_model(const Node& n) {
  n.object(
      {"name", "paper", "file", "builtin_size", "raw", "surfaces", "views", "zoom", "optional"});
  ModelSpec m;
  if (!n.has("name")) n.fail("a model needs a name");
  if (!n.has("file")) n.fail("a model needs a file (a volume file or builtin:NAME)");
  if (!n.has("surfaces")) n.fail("a model needs surfaces");
  m.name = n["name"].string();
  if (m.name.empty()) n["name"].fail("must not be empty");
  m.paper = n.has("paper") ? n["paper"].string() : m.name;
  m.file = n["file"].string();
  if (n.has("builtin_size")) m.builtin_size = n["builtin_size"].integer(8, 1024);
  if (n.has("raw")) m.raw = parse_raw(n["raw"]);
  m.surfaces = parse_each(n["surfaces"], parse_surface);
  if (n.has("views")) m.views = parse_each(n["views"], parse_view);
  if (n.has("zoom")) {
    m.zoom = n["zoom"].number();
    if (!(m.zoom > 0)) n["zoom"].fail("must be positive");
  }
  if (n.has("optional")) m.optional = n["optional"].boolean();
  return m;
}

std::vector<int> parse_int_list(const Node& n, int lo, int hi, bool allow_empty = false) {
  std::vector<int> out;
  for (std::size_t i = 0, c = n.array(allow_empty); i < c; ++i) out.push_back(n[i].integer(lo, hi));
  return out;
}

ScalingSpec parse_scaling(const Node& n) {
  n.object({"model", "n", "image_sizes", "gpu_image_sizes", "volume_sizes", "volume_image_size",
            "reps"});
  ScalingSpec s;
  if (!n.has("model")) n.fail("scaling needs a model (a model name of this manifest)");
  s.model = n["model"].string();
  if (n.has("n")) s.n = n["n"].integer(kMinN, kMaxN);
  if (n.has("image_sizes")) s.image_sizes = parse_each(n["image_sizes"], parse_size);
  if (n.has("gpu_image_sizes")) s.gpu_image_sizes = parse_each(n["gpu_image_sizes"], parse_size);
  if (n.has("volume_sizes")) s.volume_sizes = parse_int_list(n["volume_sizes"], 8, 2048);
  if (n.has("volume_image_size")) s.volume_image_size = parse_size(n["volume_image_size"]);
  if (n.has("reps")) s.reps = n["reps"].integer(1, 1000);
  return s;
}

PeerSpec parse_peers(const Node& n) {
  n.object({"enabled", "modes", "sizes", "frames", "warmup"});
  PeerSpec p;
  if (n.has("enabled")) p.enabled = n["enabled"].boolean();
  if (n.has("modes")) {
    p.modes.clear();
    const Node modes = n["modes"];
    for (std::size_t i = 0, c = modes.array(); i < c; ++i) {
      const std::string m = modes[i].string();
      if (m != "raycast" && m != "contour") modes[i].fail("a peer mode is raycast or contour");
      p.modes.push_back(m);
    }
  }
  if (n.has("sizes")) p.sizes = parse_each(n["sizes"], parse_size);
  if (n.has("frames")) p.frames = n["frames"].integer(1, 1000);
  if (n.has("warmup")) p.warmup = n["warmup"].integer(0, 1000);
  return p;
}

}  // namespace

const std::vector<ViewSpec>& views_of(const Manifest& m, const ModelSpec& model) {
  return model.views.empty() ? m.views : model.views;
}

Camera camera_for(const Volume& v, const ViewSpec& view, const ModelSpec& model, ImageSize size) {
  CameraParams p = view.camera;
  p.width = size.width;
  p.height = size.height;
  p.zoom *= model.zoom;
  return make_orbit_camera(v, p);
}

Volume load_model(const ModelSpec& m) {
  if (cli::builtin_name(m.file)) return cli::open_volume(m.file, {}, m.builtin_size).volume;
  LoadOptions load;
  load.raw = m.raw;
  return load_volume(m.file, load);
}

std::string ImageSize::text() const {
  return std::to_string(width) + "x" + std::to_string(height);
}

Manifest parse_manifest(const std::string& text, const std::string& path) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  const Node root(j, path, "");
  root.object({"name", "backends", "sizes", "n", "auto", "auto_frames", "reps", "warmup", "threads",
               "refine", "views", "models", "sheet", "scaling", "peers"});
  Manifest m;
  m.path = path;
  for (const char* required : {"sizes", "views", "models"})
    if (!root.has(required)) root.fail(std::string("missing key '") + required + "'");
  m.name = root.has("name") ? root["name"].string() : "bench";
  if (root.has("backends")) {
    m.backends.clear();
    const Node b = root["backends"];
    for (std::size_t i = 0, c = b.array(); i < c; ++i) {
      const std::string name = b[i].string();
      if (name != "cpu" && name != "gl" && name != "auto")
        b[i].fail("'" + name + "' is not a backend (cpu, gl, auto)");
      m.backends.push_back(name);
    }
  }
  m.sizes = parse_each(root["sizes"], parse_size);
  if (root.has("n"))
    m.n = parse_int_list(root["n"], kMinN, kMaxN);
  else
    for (int n = 1; n <= 10; ++n) m.n.push_back(n);
  if (root.has("auto")) m.n_auto = root["auto"].boolean();
  if (root.has("auto_frames")) m.auto_frames = root["auto_frames"].integer(1, 100);
  if (root.has("reps")) m.reps = root["reps"].integer(1, 1000);
  if (root.has("warmup")) m.warmup = root["warmup"].integer(0, 100);
  if (root.has("threads")) m.threads = root["threads"].integer(0, 1024);
  if (root.has("refine")) m.refine_iterations = root["refine"].integer(0, 30);
  m.views = parse_each(root["views"], parse_view);
  const Node models = root["models"];
  for (std::size_t i = 0, c = models.array(); i < c; ++i) {
    ModelSpec model = parse_model(models[i]);
    for (const ModelSpec& other : m.models)
      if (other.name == model.name) models[i]["name"].fail("model '" + model.name + "' twice");
    m.models.push_back(std::move(model));
  }
  if (root.has("sheet")) {
    const Node s = root["sheet"];
    s.object({"n", "size"});
    if (s.has("n")) m.sheet_n = parse_int_list(s["n"], 1, 64, true);  // empty: no sheets
    if (s.has("size")) m.sheet_size = parse_size(s["size"]);
  }
  if (root.has("scaling")) {
    m.scaling = parse_scaling(root["scaling"]);
    const bool known = std::any_of(m.models.begin(), m.models.end(),
                                   [&](const ModelSpec& x) { return x.name == m.scaling->model; });
    if (!known) root["scaling"]["model"].fail("no model named '" + m.scaling->model + "'");
  }
  if (root.has("peers")) m.peers = parse_peers(root["peers"]);
  return m;
}

Manifest load_manifest(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot read the manifest");
  std::stringstream text;
  text << f.rdbuf();
  return parse_manifest(text.str(), path);
}

}  // namespace isocast::bench
