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

template <class T>
emscripten::val heap_view(const T* data, std::size_t count) {
  return emscripten::val(emscripten::typed_memory_view(count, data));
}
emscripten::val gpu_params(const Session& s) {
  return heap_view(s.gpu_params().data(), s.gpu_params().size());
}
emscripten::val gpu_pyramid(const Session& s) {
  return heap_view(s.gpu_pyramid().data(), s.gpu_pyramid().size());
}
emscripten::val gpu_voxels(const Session& s) {
  const auto [data, bytes] = s.gpu_voxels();
  return heap_view(data, bytes);
}
// A buffer of `count` words in the heap for the page to fill (T's or the image's words).
emscripten::val gpu_words(Session& s, double count) {
  auto& w = s.gpu_words(std::size_t(count));
  return heap_view(w.data(), w.size());
}

emscripten::val frame_layers(const Session& s) { return heap_view(s.layers().data(), s.layers().size()); }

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
      .function("layers", &frame_layers)
      .function("preset", &Session::preset)
      .function("defaultView", &Session::default_view)
      .function("gpuBegin", &Session::gpu_begin)
      .function("gpuParams", &gpu_params)
      .function("gpuPyramid", &gpu_pyramid)
      .function("gpuVolume", &Session::gpu_volume)
      .function("gpuVoxels", &gpu_voxels)
      .function("gpuWords", &gpu_words)
      .function("gpuAnalyze", &Session::gpu_analyze)
      .function("gpuEnd", &Session::gpu_end);
  emscripten::function("memoryLimit", &Session::memory_limit);
  emscripten::function("builtinNames", &builtin_names_json);
}
