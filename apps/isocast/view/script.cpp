#include "script.h"

#include <algorithm>
#include <cmath>

#include "isocast/error.h"
#include "volume_source.h"

namespace isocast::cli {
namespace {

double number(const std::string& s, const std::string& step) {
  return parse_number(s, "--script step '" + step + "'");
}

}  // namespace

Script::Script(const std::string& text) {
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(';', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    begin = end + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    Step s;
    s.key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    auto bad = [&](const std::string& why) {
      throw InputError("--script step '" + item + "': " + why);
    };
    if ((s.key == "quit") != value.empty())
      bad(s.key == "quit" ? "takes no value" : "needs =VALUE");
    if (s.key == "frames") {
      s.a = number(value, item);
      if (s.a < 1 || s.a > 100000 || s.a != std::floor(s.a)) bad("expected a frame count");
    } else if (s.key == "orbit") {
      const std::size_t comma = value.find(',');
      if (comma == std::string::npos) bad("expected DAZIMUTH,DELEVATION in degrees");
      s.a = number(value.substr(0, comma), item);
      s.b = number(value.substr(comma + 1), item);
    } else if (s.key == "zoom") {
      s.a = number(value, item);
      if (!(s.a > 0)) bad("expected a positive factor");
    } else if (s.key == "method") {
      const std::optional<Method> m = parse_method(value);
      if (!m) bad("expected baseline or twopass");
      s.method = *m;
    } else if (s.key == "skip") {
      const std::optional<SkipMode> m = parse_skip_mode(value);
      if (!m) bad("expected minmax or none");
      s.skip = *m;
    } else if (s.key == "certify") {
      if (value != "on" && value != "off") bad("expected on or off");
      s.on = value == "on";
    } else if (s.key == "n") {
      s.a = value == "auto" ? 0 : number(value, item);
      if (s.a < 0 || s.a > kMaxN || s.a != std::floor(s.a) || (s.a == 0 && value != "auto"))
        bad("expected an integer in 1..64 or auto");
    } else if (s.key == "time") {
      s.a = number(value, item);
      if (s.a < 0 || s.a != std::floor(s.a)) bad("expected a time step, from 0");
    } else if (s.key == "play") {
      if (value != "on" && value != "off") bad("expected on or off");
      s.on = value == "on";
    } else if (s.key == "overlay") {
      bool known = false;
      for (Overlay o : kOverlays)
        if (value == overlay_name(o)) s.overlay = o, known = true;
      if (!known) bad("expected image, classes, t or diff");
    } else if (s.key == "screenshot" || s.key == "save-view" || s.key == "load-view") {
      s.text = value;
    } else if (s.key != "quit") {
      bad("unknown step; the steps are frames, orbit, zoom, method, skip, certify, n, time, "
          "play, overlay, screenshot, save-view, load-view, quit");
    }
    steps_.push_back(std::move(s));
  }
}

bool Script::advance(ViewerState& state) {
  if (frames_left_ > 0) {
    --frames_left_;
    return true;
  }
  if (next_ >= steps_.size()) return false;
  const Step& s = steps_[next_++];
  CameraParams& c = state.view.camera;
  if (s.key == "frames") {
    frames_left_ = int(s.a) - 1;
    return true;
  }
  if (s.key == "orbit") {
    c.azimuth_deg += s.a;
    c.elevation_deg = std::clamp(c.elevation_deg + s.b, -90.0, 90.0);
  } else if (s.key == "zoom") {
    c.zoom = std::clamp(c.zoom * s.a, 0.01, 1000.0);
  } else if (s.key == "method") {
    state.view.method = s.method;
  } else if (s.key == "skip") {
    state.view.skip = s.skip;
  } else if (s.key == "certify") {
    state.view.certify = s.on;
  } else if (s.key == "n") {
    state.view.n = int(s.a);
  } else if (s.key == "time") {
    state.time_step = std::int64_t(s.a);
  } else if (s.key == "play") {
    state.playing = s.on;
  } else if (s.key == "overlay") {
    state.overlay = s.overlay;
  } else if (s.key == "screenshot") {
    state.screenshot = s.text;
  } else if (s.key == "save-view") {
    state.save_view = s.text;
  } else if (s.key == "load-view") {
    state.load_view = s.text;
  } else {
    state.quit = true;
  }
  return false;
}

}  // namespace isocast::cli
