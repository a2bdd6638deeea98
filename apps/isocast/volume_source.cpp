#include "volume_source.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/histogram.h"

namespace isocast::cli {

double parse_number(const std::string& s, const std::string& what) {
  double v = 0;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || !std::isfinite(v))
    throw InputError(what + ": '" + s + "' is not a number");
  return v;
}

std::unique_ptr<Renderer> open_renderer(const std::string& backend, const RendererOptions& options,
                                        std::string* why) {
  try {
    return make_renderer(backend, options, why);
  } catch (const InputError& e) {
    throw InputError(std::string("--") + e.what() + " (--backend cpu)");
  }
}

void warn_empty_surfaces(const Volume& volume, const std::vector<Surface>& surfaces) {
  const ValueRange r = volume.range();
  const std::string range = number_text(r.min) + ".." + number_text(r.max);
  for (const Surface& s : surfaces) {
    // A crossing is a change of value >= iso along the ray: none where every value is >= iso.
    if (s.value > r.min && s.value <= r.max) continue;
    const std::string where =
        s.value == r.min ? "is the smallest value of " : "is outside the values of ";
    std::fprintf(stderr, "isocast: warning: isovalue %s %s%s, %s: its surface is empty\n",
                 number_text(s.value).c_str(), where.c_str(), volume.source.c_str(), range.c_str());
  }
}

void check_step(const Volume& volume, const RenderSettings& settings) {
  try {
    resolve_step(volume, settings);
  } catch (const InputError& e) {
    throw InputError(std::string("--") + e.what());  // the library says "step ..."
  }
}

std::optional<std::string> builtin_name(const std::string& spec) {
  const std::string prefix = "builtin:";
  if (spec.rfind(prefix, 0) != 0) return std::nullopt;
  return spec.substr(prefix.size());
}

VolumeSeries open_series(const std::string& spec, const LoadOptions& options, int builtin_size,
                         int builtin_steps) {
  if (const auto name = builtin_name(spec))
    return builtin_series(*name, builtin_size, builtin_steps);
  return VolumeSeries::open(spec, options);
}

OpenedVolume open_volume(const std::string& spec, const LoadOptions& options, int builtin_size,
                         int builtin_steps) {
  OpenedVolume out;
  out.series = open_series(spec, options, builtin_size, builtin_steps);
  check_time_step(out.series, options.time_step);
  if (const auto name = builtin_name(spec)) {
    BuiltinVolume b =
        make_builtin(*name, builtin_size, double(options.time_step) / double(out.series.steps()));
    out.volume = std::move(b.volume);
    out.builtin_surfaces = std::move(b.surfaces);
    return out;
  }
  out.volume = out.series.load(options.time_step);
  return out;
}

const Histogram& OpenedVolume::histogram() const {
  if (!histogram_) histogram_ = compute_histogram(volume);
  return *histogram_;
}

std::vector<Surface> OpenedVolume::default_surfaces() const {
  if (!builtin_surfaces.empty()) return builtin_surfaces;
  const std::vector<double> iso = suggest_isovalues(histogram(), 1);
  if (iso.empty()) return {};
  return {{iso.front(), {0.9f, 0.8f, 0.7f, 1}}};
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!(f << text)) throw InputError(path + ": cannot write the file");
}

Rgba parse_rgb(const std::string& text, const std::string& what) {
  if (text.size() != 6 || text.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    throw InputError(what + ": colour '" + text + "' is not RRGGBB hex");
  const unsigned v = std::stoul(text, nullptr, 16);
  return {((v >> 16) & 255) / 255.0f, ((v >> 8) & 255) / 255.0f, (v & 255) / 255.0f, 1};
}

Surface parse_surface(const std::string& text) {
  const std::string what = "--iso " + text;
  Surface s;
  const auto c1 = text.find(':');
  s.value = parse_number(text.substr(0, c1), what);
  if (c1 == std::string::npos) return s;
  const auto c2 = text.find(':', c1 + 1);
  s.color = parse_rgb(text.substr(c1 + 1, c2 == std::string::npos ? c2 : c2 - c1 - 1), what);
  if (c2 != std::string::npos) {
    const double a = parse_number(text.substr(c2 + 1), what);
    if (a <= 0 || a > 1) throw InputError(what + ": opacity must be in (0, 1]");
    s.color.a = float(a);
  }
  return s;
}

void apply_view(CameraParams& camera, const std::string& preset) {
  if (preset.empty()) return;
  CameraParams p = camera;
  p.apply(*parse_view_preset(preset));  // CLI11 has checked the name
  camera.azimuth_deg += p.azimuth_deg;
  camera.elevation_deg = std::clamp(camera.elevation_deg + p.elevation_deg, -90.0, 90.0);
}

int parse_n(const std::string& text) {
  if (text == "auto") return 0;
  int n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || n < kMinN || n > kMaxN)
    throw InputError("--n '" + text + "': give an integer in 1..64 or auto");
  return n;
}

void parse_size(const std::string& text, int& width, int& height) {
  // "WxH", or "N" for a square.
  const auto x = text.find('x');
  const std::string bad = "--size '" + text + "' is not WxH or N (a square)";
  double w = 0, h = 0;
  try {
    w = parse_number(text.substr(0, x), "--size");
    h = x == std::string::npos ? w : parse_number(text.substr(x + 1), "--size");
  } catch (const InputError&) {
    throw InputError(bad);
  }
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide || w != int(w) || h != int(h))
    throw InputError("--size '" + text + "': width and height must be integers in 1..16384");
  width = int(w);
  height = int(h);
}

}  // namespace isocast::cli
