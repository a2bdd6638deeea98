// The GL backend's Renderer: uploads the volume once, runs the kernels of shaders/raycast.comp
// (the baseline, or pass 1 into T, pass 2 from it and growth's rounds) and reads every image
// back into the Frame.
// The semantics are the CPU reference's (src/cpu); tests/gl_parity_test.cpp diffs the two.
//
// Where GL and CPU results can differ (all float rounding, none by design):
// - Rays: the CPU builds each ray in double (Camera::ray, then world -> index) and rounds once;
//   the kernels get the index-space eye and basis rounded once on the host (frame_params.cpp)
//   and combine them per pixel in float, a few ulps off. The slab test, the lattice
//   t_in + k*h, trilinear lerps and refinement are then the same float operations in the same
//   order (`precise` forbids fma contraction; the CPU build does not contract either).
// - A sample within a few ulps of an isovalue can fall on the other side, moving a crossing
//   by one lattice step: measured on llvmpipe, 8 first hits of 1.25 M pixels (0.0006%) lie in
//   another lattice interval, and sample counts differ by at most 0.0011%.
// - sqrt, pow and division in shading and finalize: GLSL allows a few ulps (pow more), so a
//   colour may differ by one 8-bit step (PSNR 88-94 dB against the CPU).
#include <epoxy/gl.h>

#include <array>
#include <chrono>
#include <future>
#include <map>
#include <mutex>
#include <vector>

#include "gl/egl_context.h"
#include "gl/frame_params.h"
#include "gl/shader_program.h"
#include "gl/volume_texture.h"
#include "isocast/adaptive.h"
#include "isocast/error.h"
#include "isocast/gl.h"

namespace isocast {
namespace {

using gl::shared::AuxTexel;
using gl::shared::FrameParams;

enum class Kernel { Baseline, Pass1, Pass2, GrowList, Grow };

// The growth buffer's header (shaders/raycast.comp GrowthBuffer), reset before every round:
// hits, candidates, the march's indirect dispatch (x, y, z) and padding; the list follows.
constexpr std::uint32_t kGrowthHeader[8] = {0, 0, 0, 1, 1, 0, 0, 0};

GLuint groups(int items) {
  return GLuint((items + ISOCAST_LOCAL_SIZE - 1) / ISOCAST_LOCAL_SIZE);
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

// T's texels hold their first layer + 1 in the header's low 4 bits (shaders/shared.h).
AuxAnalysis analyze_texels(const AuxTexel* t, int width, int height) {
  Image<std::int8_t> layers(width, height);
  for (std::size_t i = 0; i < layers.pixels.size(); ++i)
    layers.pixels[i] = std::int8_t(int(t[i].header & 0xFu) - 1);
  return analyze_aux(layers);
}

class GlRenderer final : public Renderer {
 public:
  GlRenderer(std::unique_ptr<gl::EglContext> context, const GlOptions& options)
      : context_(std::move(context)), options_(options) {
    context_->make_current();
    const std::string r = gl_string(GL_RENDERER);
    renderer_ = r + ", OpenGL " + gl_string(GL_VERSION) + " (" + context_->platform() + ")";
    // Mesa's software rasterisers run compute work when it is flushed, outside the timer
    // queries (which read ~0 there): time their passes on the host around glFinish instead.
    host_timing_ =
        r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos;
    glCreateBuffers(1, &params_);
    glNamedBufferStorage(params_, sizeof(FrameParams), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glCreateBuffers(1, &counters_);
    glNamedBufferStorage(counters_, 2 * ISOCAST_COUNTER_COUNT * sizeof(std::uint32_t), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
    glCreateQueries(GL_TIME_ELAPSED, kQueries, queries_);
    context_->release();
  }

  ~GlRenderer() override {
    std::lock_guard<std::mutex> lock(mutex_);
    context_->make_current();
    programs_.clear();
    volume_.reset();
    release_images();
    if (aux_) glDeleteBuffers(1, &aux_);
    if (aux_stage_) glDeleteBuffers(1, &aux_stage_);
    glDeleteBuffers(1, &params_);
    glDeleteBuffers(1, &counters_);
    if (growth_) glDeleteBuffers(1, &growth_);
    glDeleteQueries(kQueries, queries_);
  }

  std::string name() const override { return "gl"; }

  Frame render(const Volume& volume, const Camera& camera,
               const RenderSettings& settings) override {
    check_render_inputs(volume, camera);
    // One frame at a time, from any thread: the context is current only inside render().
    std::lock_guard<std::mutex> lock(mutex_);
    context_->make_current();
    struct Release {
      const gl::EglContext& c;
      ~Release() { c.release(); }
    } release{*context_};
    const gl::VolumeTexture& vt = texture_for(volume);
    const bool hw = options_.hardware_filtering;
    FrameParams fp = gl::make_frame_params(volume, camera, settings, hw ? vt.value_scale() : 1.0);
    const std::array<int, 3>& grid = vt.brick_grid();
    const std::array<int, 3>& stride = vt.brick_stride();
    fp.bricks = {grid[0], grid[1], grid[2], 0};
    fp.brick_stride = {stride[0], stride[1], stride[2], 0};
    const bool twopass = settings.method == Method::TwoPass;
    const bool stats = settings.collect_stats;
    const bool analyze = twopass && settings.analyze_aux;
    const bool grow = twopass && settings.growth;
    const int width = camera.width, height = camera.height;
    const int aw = fp.image.z, ah = fp.image.w;

    glNamedBufferSubData(params_, 0, sizeof fp, &fp);
    ensure_images(width, height);
    if (twopass) ensure_aux(std::size_t(aw) * std::size_t(ah));
    if (stats) {
      const std::uint32_t zero = 0;
      glClearNamedBufferData(counters_, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    }
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, params_);
    glBindTextureUnit(0, hw ? vt.filtered() : vt.exact());
    if (vt.brick_count() > 1) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, vt.brick_offsets());
    glBindImageTexture(0, color_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    glBindImageTexture(1, depth_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
    glBindImageTexture(2, layer_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R8I);
    glBindImageTexture(3, class_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R8UI);
    if (grow) {
      glBindImageTexture(4, searched_, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32I);
      glBindImageTexture(5, found_, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32I);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, growth_);
      glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, growth_);
    }
    if (twopass) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, aux_);
    if (stats) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, counters_);

    // GPU time per pass by timer queries; the baseline is one pass, reported as pass 2 (as the
    // CPU does).
    // Programs first: a first use compiles, which must not count as render time.
    const GLuint pass1 = twopass ? program(Kernel::Pass1, vt, stats, grow) : 0;
    const GLuint pass2 = program(twopass ? Kernel::Pass2 : Kernel::Baseline, vt, stats, grow);
    const GLuint grow_list = grow ? program(Kernel::GrowList, vt, stats, grow) : 0;
    const GLuint grow_march = grow ? program(Kernel::Grow, vt, stats, grow) : 0;
    GLuint64 ns[3] = {0, 0, 0};
    using Clock = std::chrono::steady_clock;
    auto host_ns = [](Clock::time_point t0) {
      return GLuint64(
          std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
    };
    if (host_timing_) glFinish();
    auto t0 = Clock::now();
    if (twopass) {
      glBeginQuery(GL_TIME_ELAPSED, queries_[0]);
      glUseProgram(pass1);
      glDispatchCompute(groups(aw), groups(ah), 1);
      glEndQuery(GL_TIME_ELAPSED);
      glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
      if (analyze) {
        // The adaptive n's readback (algorithm.md §3): T is copied on the GPU into a persistently
        // mapped buffer (the buffer-object form of a PBO) behind a fence, so the CPU can read it
        // as soon as pass 1 is done, while pass 2 still runs.
        glCopyNamedBufferSubData(aux_, aux_stage_, 0, 0,
                                 GLsizeiptr(std::size_t(aw) * ah * sizeof(AuxTexel)));
        aux_fence_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
        glFlush();
      }
      if (host_timing_) glFinish(), ns[0] = host_ns(t0), t0 = Clock::now();
    }
    glBeginQuery(GL_TIME_ELAPSED, queries_[1]);
    glUseProgram(pass2);
    glDispatchCompute(groups(width), groups(height), 1);
    glEndQuery(GL_TIME_ELAPSED);
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT |
                    GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    glFlush();
    // The analysis runs on a worker thread while the GPU draws pass 2 and this thread waits for
    // it and reads the frame back; the frame pays only for what is left when both are done.
    std::future<AuxAnalysis> analysis;
    double analysis_ms = 0;
    if (analyze) {
      GLenum waited = GL_TIMEOUT_EXPIRED;
      while (waited == GL_TIMEOUT_EXPIRED)  // pass 1 and the copy, however long they take
        waited = glClientWaitSync(aux_fence_, GL_SYNC_FLUSH_COMMANDS_BIT, 1000000000);
      glDeleteSync(aux_fence_);
      if (waited == GL_WAIT_FAILED) throw std::runtime_error("OpenGL: waiting for T's copy failed");
      const auto* staged = static_cast<const AuxTexel*>(aux_stage_map_);
      analysis = std::async(std::launch::async, [staged, aw, ah, &analysis_ms] {
        const auto a0 = std::chrono::steady_clock::now();
        AuxAnalysis a = analyze_texels(staged, aw, ah);
        analysis_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a0)
                .count();
        return a;
      });
    }
    if (host_timing_) glFinish(), ns[1] = host_ns(t0), t0 = Clock::now();
    // Growth (src/cpu/growth.h): rounds until one finds nothing. A round lists its candidates
    // over the image, then marches them in an indirect dispatch over that list. Its two counts
    // are read back, a wait of a few microseconds on a GPU, to know whether to run the next.
    int rounds = 0, queried = 0;
    std::uint64_t grown_hits = 0;
    if (grow) {
      const GLint list_round = glGetUniformLocation(grow_list, "u_round");
      const GLint march_round = glGetUniformLocation(grow_march, "u_round");
      std::uint32_t found[2] = {1, 0};  // this round's hits and candidates
      for (int round = 1; found[0] > 0 && round <= ISOCAST_GROWTH_MAX_ROUNDS; ++round) {
        glNamedBufferSubData(growth_, 0, sizeof kGrowthHeader, kGrowthHeader);
        glProgramUniform1i(grow_list, list_round, round);
        glProgramUniform1i(grow_march, march_round, round);
        glBeginQuery(GL_TIME_ELAPSED, queries_[1 + round]);
        glUseProgram(grow_list);
        glDispatchCompute(groups(width), groups(height), 1);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT);
        glUseProgram(grow_march);
        glDispatchComputeIndirect(2 * sizeof(std::uint32_t));
        glEndQuery(GL_TIME_ELAPSED);
        glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT |
                        GL_TEXTURE_UPDATE_BARRIER_BIT);
        glGetNamedBufferSubData(growth_, 0, sizeof found, found);
        grown_hits += found[0];
        queried = round;
        if (found[1] > 0) rounds = round;  // as the CPU counts: rounds that marched a pixel
      }
      if (host_timing_) ns[2] = host_ns(t0);
    }
    if (!host_timing_) {
      if (twopass) glGetQueryObjectui64v(queries_[0], GL_QUERY_RESULT, &ns[0]);
      glGetQueryObjectui64v(queries_[1], GL_QUERY_RESULT, &ns[1]);  // waits for the GPU
      for (int r = 1; r <= queried; ++r) {
        GLuint64 round_ns = 0;
        glGetQueryObjectui64v(queries_[1 + r], GL_QUERY_RESULT, &round_ns);
        ns[2] += round_ns;
      }
    }

    // Readback, timed on the host: the kernels are done, so this is the transfer alone.
    const auto read_start = std::chrono::steady_clock::now();
    Frame frame;
    frame.color = Image<Rgba8>(width, height);
    frame.depth = Image<float>(width, height);
    frame.layer = Image<std::int8_t>(width, height);
    frame.pixel_class = Image<std::uint8_t>(width, height);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    const GLsizei px = GLsizei(std::size_t(width) * std::size_t(height));
    glGetTextureImage(color_, 0, GL_RGBA, GL_UNSIGNED_BYTE, px * 4, frame.color.pixels.data());
    glGetTextureImage(depth_, 0, GL_RED, GL_FLOAT, px * 4, frame.depth.pixels.data());
    glGetTextureImage(layer_, 0, GL_RED_INTEGER, GL_BYTE, px, frame.layer.pixels.data());
    glGetTextureImage(class_, 0, GL_RED_INTEGER, GL_UNSIGNED_BYTE, px,
                      frame.pixel_class.pixels.data());
    if (twopass) {
      std::vector<AuxTexel> t(std::size_t(aw) * std::size_t(ah));
      glGetNamedBufferSubData(aux_, 0, GLsizeiptr(t.size() * sizeof(AuxTexel)), t.data());
      frame.aux_depth = Image<float>(aw, ah);
      frame.aux_layer = Image<std::int8_t>(aw, ah);
      for (std::size_t i = 0; i < t.size(); ++i) {
        frame.aux_depth.pixels[i] = t[i].depth;
        frame.aux_layer.pixels[i] = std::int8_t(int(t[i].header & 0xFu) - 1);
      }
    }
    std::uint32_t words[2 * ISOCAST_COUNTER_COUNT] = {};
    if (stats) glGetNamedBufferSubData(counters_, 0, sizeof words, words);
    const double read_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - read_start)
            .count();
    if (const GLenum e = glGetError(); e != GL_NO_ERROR)
      throw std::runtime_error("OpenGL error " + std::to_string(e) + " in the GL renderer");

    FrameStats& s = frame.stats;
    s.backend = "gl";
    s.method = method_name(settings.method);
    s.renderer = renderer_;
    s.width = width;
    s.height = height;
    s.n = twopass ? settings.n : 1;
    s.threads = 1;
    s.step = fp.box_hi.w;
    s.bricks = vt.brick_count();
    auto counter = [&](int c) {
      return std::uint64_t(words[2 * c]) | (std::uint64_t(words[2 * c + 1]) << 32);
    };
    if (stats) {
      s.samples_pass1 = counter(ISOCAST_COUNTER_PASS1);
      s.samples_pass2 = counter(ISOCAST_COUNTER_PASS2);
      s.samples_shading = counter(ISOCAST_COUNTER_SHADING);
      s.grown_pixels = counter(ISOCAST_COUNTER_GROWN);
      for (int c = 0; c < kPixelClassCount; ++c)
        s.class_samples[c] = counter(ISOCAST_COUNTER_CLASS_SAMPLES + c);
      // Pass-1 rays are the Traced class's samples, as on the CPU.
      s.class_samples[int(PixelClass::Traced)] += s.samples_pass1;
      s.samples = s.samples_pass1 + s.samples_pass2;
    }
    // Pixel counts come from the class image, so they cost the GPU nothing.
    for (auto c : frame.pixel_class.pixels) s.class_pixels[c < kPixelClassCount ? c : 0]++;
    for (auto l : frame.layer.pixels) s.hit_pixels += l != kMissLayer;
    if (analyze) {
      const auto w0 = std::chrono::steady_clock::now();
      s.aux = analysis.get();
      s.analysis_wait_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
      s.analysis_ms = analysis_ms;
      s.aux_analyzed = true;
    }
    s.time_pass1_ms = double(ns[0]) * 1e-6;
    s.time_pass2_ms = double(ns[1]) * 1e-6;
    s.time_growth_ms = double(ns[2]) * 1e-6;
    s.grown_hits = grown_hits;
    s.growth_rounds = rounds;
    // time_ms: the GPU time of the passes (timer queries; host clock around glFinish on Mesa's
    // software rasterisers) plus the host's readback time; not
    // the upload of a new volume nor shader compilation, which happen once.
    s.time_ms = s.time_pass1_ms + s.time_pass2_ms + s.time_growth_ms + read_ms + s.analysis_wait_ms;
    return frame;
  }

 private:
  const gl::VolumeTexture& texture_for(const Volume& volume) {
    if (!volume_ || !volume_->holds(volume)) {
      volume_.reset();  // free the old one first: two large volumes may not fit together
      volume_ = gl::VolumeTexture::upload(volume, options_.max_brick_size);
    }
    return *volume_;
  }

  GLuint program(Kernel k, const gl::VolumeTexture& vt, bool stats, bool grow) {
    std::vector<std::string> defines;
    defines.push_back(k == Kernel::Baseline   ? "ISOCAST_METHOD_BASELINE 1"
                      : k == Kernel::Pass1    ? "ISOCAST_METHOD_PASS1 1"
                      : k == Kernel::Pass2    ? "ISOCAST_METHOD_PASS2 1"
                      : k == Kernel::GrowList ? "ISOCAST_METHOD_GROW_LIST 1"
                                              : "ISOCAST_METHOD_GROW 1");
    if (k == Kernel::Pass1) defines.push_back("ISOCAST_RECORD_CROSSINGS 1");
    if (k == Kernel::Pass2 && grow) defines.push_back("ISOCAST_GROWTH 1");
    if (stats) defines.push_back("ISOCAST_STATS 1");
    if (options_.hardware_filtering)
      defines.push_back("ISOCAST_HW_LINEAR 1");
    else if (vt.fetch() == gl::VolumeTexture::Fetch::UInt)
      defines.push_back("ISOCAST_VOLUME_UINT 1");
    else if (vt.fetch() == gl::VolumeTexture::Fetch::Int)
      defines.push_back("ISOCAST_VOLUME_INT 1");
    else
      defines.push_back("ISOCAST_VOLUME_FLOAT 1");
    if (vt.brick_count() > 1) defines.push_back("ISOCAST_BRICKED 1");
    std::string key;
    for (const auto& d : defines) key += d + ";";
    auto it = programs_.find(key);
    if (it == programs_.end())
      it = programs_
               .emplace(key, gl::ShaderProgram::compute(
                                 defines, {"shared.h", "ray_common.glsl", "raycast.comp"}))
               .first;
    return it->second.id();
  }

  void release_images() {
    for (GLuint* t : {&color_, &depth_, &layer_, &class_, &searched_, &found_})
      if (*t) glDeleteTextures(1, t), *t = 0;
  }

  void ensure_images(int w, int h) {
    if (w == image_w_ && h == image_h_) return;
    release_images();
    auto make = [&](GLuint& t, GLenum format) {
      glCreateTextures(GL_TEXTURE_2D, 1, &t);
      glTextureStorage2D(t, 1, format, w, h);
    };
    make(color_, GL_RGBA8);
    make(depth_, GL_R32F);
    make(layer_, GL_R8I);
    make(class_, GL_R8UI);
    make(searched_, GL_R32I);
    make(found_, GL_R32I);
    // Growth's header and candidate list: at most every pixel is a candidate once.
    if (growth_) glDeleteBuffers(1, &growth_);
    glCreateBuffers(1, &growth_);
    glNamedBufferStorage(
        growth_, GLsizeiptr(sizeof kGrowthHeader + std::size_t(w) * h * sizeof(std::uint32_t)),
        nullptr, GL_DYNAMIC_STORAGE_BIT);
    image_w_ = w;
    image_h_ = h;
  }

  void ensure_aux(std::size_t texels) {
    if (texels <= aux_texels_) return;
    if (aux_) glDeleteBuffers(1, &aux_);
    if (aux_stage_) glDeleteBuffers(1, &aux_stage_);
    const auto bytes = GLsizeiptr(texels * sizeof(AuxTexel));
    glCreateBuffers(1, &aux_);
    glNamedBufferStorage(aux_, bytes, nullptr, 0);
    // Coherent and persistent: the worker reads it while this thread goes on issuing GL calls.
    const GLbitfield flags = GL_MAP_READ_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
    glCreateBuffers(1, &aux_stage_);
    glNamedBufferStorage(aux_stage_, bytes, nullptr, flags | GL_CLIENT_STORAGE_BIT);
    aux_stage_map_ = glMapNamedBufferRange(aux_stage_, 0, bytes, flags);
    aux_texels_ = texels;
  }

  std::unique_ptr<gl::EglContext> context_;  // first member: destroyed last
  std::mutex mutex_;
  GlOptions options_;
  std::string renderer_;
  std::map<std::string, gl::ShaderProgram> programs_;
  std::unique_ptr<gl::VolumeTexture> volume_;
  // Timer queries: pass 1, pass 2, then one per growth round.
  static constexpr int kQueries = 2 + ISOCAST_GROWTH_MAX_ROUNDS;
  GLuint params_ = 0, counters_ = 0, aux_ = 0, growth_ = 0, queries_[kQueries] = {};
  GLuint aux_stage_ = 0;  // T's copy for the CPU analysis, mapped at aux_stage_map_
  void* aux_stage_map_ = nullptr;
  GLsync aux_fence_ = nullptr;
  GLuint color_ = 0, depth_ = 0, layer_ = 0, class_ = 0;
  GLuint searched_ = 0, found_ = 0;  // growth's state per pixel (shaders/raycast.comp)
  int image_w_ = 0, image_h_ = 0;
  bool host_timing_ = false;
  std::size_t aux_texels_ = 0;
};

}  // namespace

bool gl_available(std::string* info) {
  static std::once_flag once;
  static bool ok = false;
  static std::string text;
  std::call_once(once, [] {
    try {
      auto ctx = gl::EglContext::create();
      text = gl_string(GL_RENDERER) + ", OpenGL " + gl_string(GL_VERSION) + " (" + ctx->platform() +
             ")";
      ok = true;
    } catch (const std::exception& e) {
      text = e.what();
    }
  });
  if (info) *info = text;
  return ok;
}

std::unique_ptr<Renderer> make_gl_renderer(const GlOptions& options) {
  if (options.max_brick_size < 0 || options.max_brick_size == 1)
    throw InputError("GL brick size " + std::to_string(options.max_brick_size) +
                     ": expected 0 (the GL limit) or at least 2 voxels");
  return std::make_unique<GlRenderer>(gl::EglContext::create(), options);
}

}  // namespace isocast
