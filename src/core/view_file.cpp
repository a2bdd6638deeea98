// The saved-view JSON file (include/isocast/view.h). Strict on reading: an unknown key is an
// error, so that a typo in a hand-edited file does not silently fall back to a default.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>

#include "isocast/error.h"
#include "isocast/view.h"

namespace isocast {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kFormat = "isocast-view";

// The shortest decimal that reads back as the same float: 0.9f is written as 0.9, not as the
// double 0.8999999761581421.
// (The fewest %g digits that read back as v: the web build's libc++ has no float to_chars.)
double float_for_json(float v) {
  char buf[32];
  for (int digits = 1; digits < 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, double(v));
    if (std::strtof(buf, nullptr) == v) return std::strtod(buf, nullptr);
  }
  std::snprintf(buf, sizeof buf, "%.9g", double(v));
  return std::strtod(buf, nullptr);
}

// Reads one object's keys, naming each by its path ("camera.zoom", "surfaces[1].color").
class Reader {
 public:
  Reader(const std::string& origin, const Json& object, std::string path)
      : origin_(origin), object_(object), path_(std::move(path)) {
    if (!object_.is_object()) fail("", "expected an object");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw_file_error(
        origin_,
        (key.empty() ? (path_.empty() ? "the top level" : path_) : name(key)) + ": " + what);
  }
  std::string name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& origin() const { return origin_; }

  const Json* find(const std::string& key) {
    known_.insert(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  void number(const std::string& key, double& out, double lo, double hi) {
    if (const Json* v = find(key)) {
      if (!v->is_number()) fail(key, "expected a number");
      const double d = v->get<double>();
      if (!(d >= lo && d <= hi)) fail(key, Json(d).dump() + " is outside " + range(lo, hi));
      out = d;
    }
  }
  void integer(const std::string& key, int& out, int lo, int hi) {
    if (const Json* v = find(key)) {
      if (!v->is_number_integer()) fail(key, "expected an integer");
      const auto i = v->get<std::int64_t>();
      if (i < lo || i > hi)
        fail(key,
             std::to_string(i) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
      out = int(i);
    }
  }
  void boolean(const std::string& key, bool& out) {
    if (const Json* v = find(key)) {
      if (!v->is_boolean()) fail(key, "expected true or false");
      out = v->get<bool>();
    }
  }
  void string(const std::string& key, std::string& out) {
    if (const Json* v = find(key)) {
      if (!v->is_string()) fail(key, "expected a string");
      out = v->get<std::string>();
    }
  }
  // Call after reading every key this object may have.
  void reject_unknown() const {
    for (const auto& [key, value] : object_.items())
      if (!known_.count(key)) fail(key, "unknown key");
  }

 private:
  static std::string range(double lo, double hi) {
    return Json(lo).dump() + ".." + Json(hi).dump();
  }
  const std::string& origin_;
  const Json& object_;
  std::string path_;
  std::set<std::string> known_;
};

constexpr double kInf = HUGE_VAL;

void read_camera(Reader& top, CameraParams& c) {
  const Json* j = top.find("camera");
  if (!j) return;
  Reader r(top.origin(), *j, "camera");
  r.number("azimuth", c.azimuth_deg, -kInf, kInf);
  r.number("elevation", c.elevation_deg, -90, 90);
  r.number("zoom", c.zoom, 0.01, 1000);
  r.number("fov", c.fov_deg, 1, 170);
  r.boolean("orthographic", c.orthographic);
  r.integer("width", c.width, 1, kMaxImageSide);
  r.integer("height", c.height, 1, kMaxImageSide);
  r.reject_unknown();
}

Surface read_surface(const std::string& origin, const Json& j, const std::string& path) {
  Reader r(origin, j, path);
  Surface s;
  if (!r.find("value")) r.fail("value", "missing");
  r.number("value", s.value, -kInf, kInf);
  if (const Json* c = r.find("color")) {
    if (!c->is_array() || c->size() != 3) r.fail("color", "expected [red, green, blue] in 0..1");
    float* rgb[3] = {&s.color.r, &s.color.g, &s.color.b};
    for (int i = 0; i < 3; ++i) {
      const Json& v = (*c)[std::size_t(i)];
      if (!v.is_number() || !(v.get<double>() >= 0 && v.get<double>() <= 1))
        r.fail("color", "expected [red, green, blue] in 0..1, got " + c->dump());
      *rgb[i] = v.get<float>();
    }
  }
  double opacity = 1;
  r.number("opacity", opacity, 0, 1);
  if (opacity == 0) r.fail("opacity", "must be in (0, 1]");
  s.color.a = float(opacity);
  r.reject_unknown();
  return s;
}

}  // namespace

std::string view_to_json(const SavedView& v) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kViewFileVersion;
  j["volume"] = v.volume;
  j["builtin_size"] = v.builtin_size;
  const CameraParams& c = v.camera;
  j["camera"] = {{"azimuth", c.azimuth_deg}, {"elevation", c.elevation_deg},   {"zoom", c.zoom},
                 {"fov", c.fov_deg},         {"orthographic", c.orthographic}, {"width", c.width},
                 {"height", c.height}};
  Json surfaces = Json::array();
  for (const Surface& s : v.surfaces)
    surfaces.push_back(
        {{"value", s.value},
         {"color",
          {float_for_json(s.color.r), float_for_json(s.color.g), float_for_json(s.color.b)}},
         {"opacity", float_for_json(s.color.a)}});
  j["surfaces"] = surfaces;
  j["method"] = method_name(v.method);
  j["n"] = v.n == 0 ? Json("auto") : Json(v.n);
  j["growth"] = v.growth;
  j["skip"] = skip_mode_name(v.skip);
  j["certify"] = v.certify;
  j["intersect"] = intersect_name(v.intersect);
  return j.dump(2) + "\n";
}

SavedView view_from_json(const std::string& text, const std::string& origin) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw_file_error(origin, std::string("not a JSON file (") + e.what() + ")");
  }
  Reader r(origin, j, "");
  std::string format;
  if (!r.find("format"))
    r.fail("format",
           "missing; a view file starts with \"format\": \"" + std::string(kFormat) + "\"");
  r.string("format", format);
  if (format != kFormat) r.fail("format", "'" + format + "' is not " + kFormat);
  int version = 0;
  if (!r.find("version")) r.fail("version", "missing");
  r.integer("version", version, 1, 1 << 30);
  if (version != kViewFileVersion)
    r.fail("version", std::to_string(version) + " is not supported; this isocast reads version " +
                          std::to_string(kViewFileVersion));

  SavedView v;
  r.string("volume", v.volume);
  r.integer("builtin_size", v.builtin_size, 8, 1024);
  read_camera(r, v.camera);
  if (const Json* s = r.find("surfaces")) {
    if (!s->is_array() || s->empty()) r.fail("surfaces", "expected a non-empty array");
    for (std::size_t i = 0; i < s->size(); ++i)
      v.surfaces.push_back(read_surface(origin, (*s)[i], "surfaces[" + std::to_string(i) + "]"));
  }
  std::string method = method_name(v.method);
  r.string("method", method);
  if (const std::optional<Method> m = parse_method(method))
    v.method = *m;
  else
    r.fail("method", "'" + method + "': expected baseline or twopass");
  if (const Json* n = r.find("n")) {
    if (n->is_string() && n->get<std::string>() == "auto")
      v.n = 0;
    else if (!n->is_number_integer() || n->get<std::int64_t>() < kMinN || n->get<std::int64_t>() > kMaxN)
      r.fail("n", n->dump() + ": expected an integer in 1..64 or \"auto\"");
    else
      v.n = n->get<int>();
  }
  r.boolean("growth", v.growth);
  std::string skip = skip_mode_name(v.skip);
  r.string("skip", skip);
  if (const std::optional<SkipMode> m = parse_skip_mode(skip))
    v.skip = *m;
  else
    r.fail("skip", "'" + skip + "': expected minmax or none");
  r.boolean("certify", v.certify);
  std::string intersect = intersect_name(v.intersect);
  r.string("intersect", intersect);
  if (const std::optional<Intersect> i = parse_intersect(intersect))
    v.intersect = *i;
  else
    r.fail("intersect", "'" + intersect + "': expected exact or sampled");
  r.reject_unknown();
  return v;
}

SavedView read_view_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw_file_error(path, "cannot open the view file");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return view_from_json(text, path);
}

void write_view_file(const std::string& path, const SavedView& view) {
  std::ofstream f(path, std::ios::binary);
  if (!(f << view_to_json(view))) throw_file_error(path, "cannot write the view file");
}

}  // namespace isocast
