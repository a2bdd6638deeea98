// The module the page's worker loads (web/src/worker.js): the Session and the build's facts.
#include <emscripten/bind.h>

#include <nlohmann/json.hpp>

#include "isocast/builtin.h"
#include "session.h"

namespace {

using isocast::web::Session;

// The last frame's pixels as a view of the heap, for the worker to copy out at once.
emscripten::val frame_pixels(const Session& s) {
  const auto& p = s.pixels();
  return emscripten::val(emscripten::typed_memory_view(
      p.size() * sizeof(p[0]), reinterpret_cast<const unsigned char*>(p.data())));
}

std::string builtin_names_json() { return nlohmann::json(isocast::builtin_names()).dump(); }

}  // namespace

EMSCRIPTEN_BINDINGS(isocast) {
  emscripten::class_<Session>("Session")
      .constructor<>()
      .function("openFile", &Session::open_file)
      .function("openBuiltin", &Session::open_builtin)
      .function("beginNifti", &Session::begin_nifti)
      .function("finishNifti", &Session::finish_nifti)
      .function("step", &Session::step)
      .function("info", &Session::info)
      .function("render", &Session::render)
      .function("pixels", &frame_pixels)
      .function("preset", &Session::preset)
      .function("defaultView", &Session::default_view);
  emscripten::function("memoryLimit", &Session::memory_limit);
  emscripten::function("builtinNames", &builtin_names_json);
}
