// The WebGL2 backend's side of the session (session.h, gpu_*): the frame's constants for the
// GPU, and the frame back from it, decoded, counted and fed to the GPU's controller of n. The
// kernels run in the page (web/src/webgl2/); this file only prepares and reads their frames.
#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/frame_params.h"
#include "core/stats_json.h"
#include "isocast/error.h"
#include "isocast/fidelity.h"
#include "json_guard.h"
#include "session.h"

namespace isocast::web {

namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

const char* gpu_format(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8: return "u8";
    case ScalarType::Int8: return "i8";
    case ScalarType::UInt16: return "u16";
    case ScalarType::Int16: return "i16";
    default: return "f32";  // converted as the CPU's sampler converts them
  }
}

}  // namespace

ControllerParams Session::gpu_controller_params() {
  ControllerParams p;
  p.predict = false;
  return p;
}

std::string Session::gpu_begin(const std::string& request) {
  return guarded([&] {
    View v = view_of(request);
    RenderSettings& s = v.settings;
    if (v.adaptive) {
      s.method = s.certify ? gpu_.controller.method() : Method::TwoPass;
      s.n = gpu_.controller.n();
    }
    const Json req = Json::parse(request);
    shader::FrameParams p = make_frame_params(volume_, v.camera, s);
    for (int a = 0; a < 3; ++a) {
      p.bricks[a] = req.at("bricks").at(a).get<int>();
      p.brick_stride[a] = req.at("stride").at(a).get<int>();
    }
    gpu_.pyramid.reset();
    double build_ms = 0;
    if (needs_pyramid(s)) {
      bool built = false;
      gpu_.pyramid = cached_minmax_pyramid(volume_, s.skip_cells, 0, &built);
      if (built) build_ms = gpu_.pyramid->build_ms;
      set_skip_params(p, *gpu_.pyramid, s);
    }
    gpu_.params.resize(sizeof p);
    std::memcpy(gpu_.params.data(), &p, sizeof p);
    gpu_.view = v;
    gpu_.analysis.reset();
    FrameStats& st = gpu_.stats;
    st = FrameStats{};
    st.backend = Backend::WebGl2;
    st.method = s.method;
    st.intersect = s.intersect;
    st.volume = volume_.source;
    st.width = v.camera.width;
    st.height = v.camera.height;
    st.n = s.method == Method::TwoPass ? s.n : 1;
    st.step = p.box_hi.w;
    st.skip = s.skip;
    st.certified = s.method == Method::TwoPass && s.certify;
    st.skip_build_ms = build_ms;
    st.skip_bytes = gpu_.pyramid ? gpu_.pyramid->bytes() : 0;
    std::string cells;
    for (int c : s.skip_cells) cells += std::to_string(c) + ",";
    return Json{{"twopass", s.method == Method::TwoPass},
                {"n", st.n},
                {"width", st.width},
                {"height", st.height},
                {"aux_width", p.image.z},
                {"aux_height", p.image.w},
                {"exact", s.intersect == Intersect::Exact},
                {"certify", st.certified},
                {"skipping", p.skip.x > 0 && (p.skip.w & ISOCAST_SKIP_MARCHES) != 0},
                {"growth", runs_growth(s)},
                {"pyramid_words", gpu_.pyramid ? gpu_.pyramid->words.size() : 0},
                {"pyramid_key", gpu_.pyramid ? cells : std::string()}}
        .dump();
  });
}

const PyramidWords& Session::gpu_pyramid() const {
  static const PyramidWords none{0};  // a one-word stand-in, never read
  return gpu_.pyramid ? gpu_.pyramid->words : none;
}

std::string Session::gpu_volume() {
  return guarded([&] {
    if (volume_.empty()) throw InputError("no volume is open");
    const char* format = gpu_format(volume_.type());
    if (gpu_.voxels.empty() && std::strcmp(format, "f32") == 0) {
      {
        gpu_.voxels.resize(volume_.voxel_count() * sizeof(float));
        auto* out = reinterpret_cast<float*>(gpu_.voxels.data());
        visit_scalar(volume_, [&](const auto* data) {
          for (std::size_t i = 0; i < volume_.voxel_count(); ++i) out[i] = float(data[i]);
        });
      }
    }
    return Json{{"format", format},
                {"dims", {volume_.dims()[0], volume_.dims()[1], volume_.dims()[2]}}}
        .dump();
  });
}

std::pair<const std::uint8_t*, std::size_t> Session::gpu_voxels() const {
  if (!gpu_.voxels.empty()) return {gpu_.voxels.data(), gpu_.voxels.size()};
  return {static_cast<const std::uint8_t*>(volume_.data()), volume_.byte_size()};
}

std::vector<std::uint32_t>& Session::gpu_words(std::size_t count) {
  gpu_.words.assign(count, 0);
  return gpu_.words;
}

// T's words: t0 of every texel (depth, color, header, t_in), then t3 (beam, work, cells | beam
// steps << 16, beam cells). The layers go to the analysis, as the CPU's two-pass analyses its T.
std::string Session::gpu_analyze() {
  return guarded([&] {
    if (gpu_.params.empty()) throw InputError("gpu_analyze without gpu_begin");
    shader::FrameParams p;
    std::memcpy(&p, gpu_.params.data(), sizeof p);
    const int tw = p.image.z, th = p.image.w;
    const std::size_t texels = std::size_t(tw) * std::size_t(th);
    if (gpu_.words.size() != 8 * texels)
      throw InputError("gpu_analyze: expected T's " + std::to_string(8 * texels) + " words");
    const auto t0 = Clock::now();
    Image<std::int8_t> layers(tw, th);
    FrameStats& st = gpu_.stats;
    const bool exact = st.intersect == Intersect::Exact;
    for (std::size_t i = 0; i < texels; ++i) {
      layers.pixels[i] = std::int8_t(int(gpu_.words[4 * i + 2] & ISOCAST_HEADER_LAYER_MASK) - 1);
      const std::uint32_t* c = &gpu_.words[4 * (texels + i)];
      (exact ? st.pass1.reads : st.pass1.samples) += c[1];
      st.pass1.cells += c[2] & 0xFFFFu;
      st.beam_steps += c[2] >> 16;
      st.beam_cells += c[3];
    }
    AnalysisStats a;
    a.aux = analyze_aux(layers);
    a.cpu_ms = ms_since(t0);
    gpu_.analysis = a;
    return std::string("{}");
  });
}

// The image's words, 4 a pixel (webgl_passes.frag store_pixel): the frame, its counts, and the
// controller's n for the next frame; then as render() answers.
std::string Session::gpu_end(const std::string& timings) {
  return guarded([&] {
    FrameStats& st = gpu_.stats;
    const int w = st.width, h = st.height;
    const std::size_t pixels = std::size_t(w) * std::size_t(h);
    if (gpu_.params.empty() || gpu_.words.size() != 4 * pixels)
      throw InputError("gpu_end: expected the image's " + std::to_string(4 * pixels) + " words");
    const Json t = Json::parse(timings);
    Frame f;
    f.color = Image<Rgba8>(w, h);
    f.depth = Image<float>(w, h);
    f.layer = Image<std::int8_t>(w, h);
    f.pixel_class = Image<std::uint8_t>(w, h);
    const bool exact = st.intersect == Intersect::Exact;
    PassStats& pass = st.method == Method::TwoPass ? st.pass2 : st.pass1;
    for (std::size_t i = 0; i < pixels; ++i) {
      const std::uint32_t* q = &gpu_.words[4 * i];
      f.color.pixels[i] = {std::uint8_t(q[0]), std::uint8_t(q[0] >> 8), std::uint8_t(q[0] >> 16),
                           std::uint8_t(q[0] >> 24)};
      std::memcpy(&f.depth.pixels[i], &q[1], sizeof(float));
      const int layer = int(q[2] & 0xFFu) - 1;
      const int cls = std::min(int((q[2] >> 8) & 0xFFu), kPixelClassCount - 1);
      f.layer.pixels[i] = std::int8_t(layer);
      f.pixel_class.pixels[i] = std::uint8_t(cls);
      st.classes[cls].pixels++;
      st.classes[cls].samples += q[3];
      (exact ? pass.reads : pass.samples) += q[3];
      pass.cells += q[2] >> 16;
      st.hit_pixels += layer >= 0;
    }
    st.skip_cells_visited = st.pass1.cells + st.pass2.cells;
    st.renderer = t.value("renderer", std::string("WebGL2"));
    st.backend_reason = t.value("reason", std::string());
    st.bricks = t.value("bricks", 1);
    st.pass1.time_ms = t.value("pass1_ms", 0.0);
    st.pass2.time_ms = t.value("pass2_ms", 0.0);
    st.upload_ms = t.value("upload_ms", 0.0);
    if (gpu_.analysis) {
      gpu_.analysis->wait_ms = t.value("analysis_wait_ms", 0.0);
      st.analysis = gpu_.analysis;
    }
    st.time_ms = st.pass1.time_ms + st.pass2.time_ms + t.value("read_ms", 0.0) +
                 (st.analysis ? st.analysis->wait_ms : 0) + st.skip_build_ms;
    if (gpu_.view.adaptive) {
      st.next_n = gpu_.controller.update(st.analysis ? st.analysis->aux : AuxAnalysis{}, st);
      st.next_method = gpu_.view.settings.certify ? gpu_.controller.method() : Method::TwoPass;
    }
    f.stats = st;
    frame_ = std::move(f);
    Json out{{"stats", stats_json(frame_.stats)}};
    if (gpu_.view.compare)
      out["fidelity"] = fidelity_json(compare_with_exact(*renderer_, volume_, gpu_.view.camera,
                                                         gpu_.view.settings, frame_));
    return out.dump();
  });
}

}  // namespace isocast::web
