// The GL backend's Renderer: keeps each volume's texture while the volume lives, runs the
// kernels of shaders/raycast.comp as the CPU runs its passes (run_pass1, start_analysis,
// run_pass2, run_growth, read_back: the names of src/cpu/twopass.cpp) and reads every image back
// into the Frame. tests/gl_parity_test.cpp diffs the two backends.
//
// Where GL and CPU results can differ (all float rounding, none by design):
// - Rays: the CPU builds each ray in double (Camera::ray, then world -> index) and rounds once;
//   the kernels get the index-space eye and basis rounded once on the host (frame_params.cpp)
//   and combine them per pixel in float, a few ulps off. The slab test, the lattice
//   t_in + k*h, trilinear lerps and refinement are then the same float operations in the same
//   order (shaders/kernel_*.glsl, compiled by both; `precise` forbids fma contraction).
// - A sample within a few ulps of an isovalue can fall on the other side, moving a crossing
//   by one lattice step (docs/design.md gives the measured share).
// - sqrt, pow and division in shading and finalize: GLSL allows a few ulps (pow more), so a
//   colour may differ by one 8-bit step.
#include <epoxy/gl.h>

#include <array>
#include <chrono>
#include <future>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

#include "core/frame_params.h"
#include "core/minmax_pyramid.h"
#include "gl/egl_context.h"
#include "gl/shader_program.h"
#include "gl/volume_texture.h"
#include "isocast/adaptive.h"
#include "isocast/error.h"
#include "isocast/gl.h"

namespace isocast {
namespace {

void check_gl_options(const GlOptions& options) {
  if (options.max_brick_size < 0 || options.max_brick_size == 1)
    throw InputError("GL brick size " + std::to_string(options.max_brick_size) +
                     " (max_brick_size): expected 0 (the GL limit) or at least 2 voxels");
}

using shader::AuxTexel;
using shader::FrameParams;
using Clock = std::chrono::steady_clock;

enum class Kernel { Baseline, Pass1, Pass2, GrowList, Grow };

GLuint groups(int items) {
  return GLuint((items + ISOCAST_LOCAL_SIZE - 1) / ISOCAST_LOCAL_SIZE);
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::int8_t texel_layer(const AuxTexel& t) {
  return std::int8_t(int(t.header & ISOCAST_HEADER_LAYER_MASK) - 1);
}

AuxAnalysis analyze_texels(const AuxTexel* t, int width, int height) {
  Image<std::int8_t> layers(width, height);
  for (std::size_t i = 0; i < layers.pixels.size(); ++i) layers.pixels[i] = texel_layer(t[i]);
  return analyze_aux(layers);
}

// GPU time per pass: timer queries, or, on Mesa's software rasterisers, which run compute work
// when it is flushed and outside the queries (they read ~0 there), the host clock around
// glFinish.
class PassTimer {
 public:
  static constexpr int kPass1 = 0, kPass2 = 1, kGrowth = 2;

  PassTimer(const GLuint* queries, bool host) : queries_(queries), host_(host) {}
  // Wraps the commands of `pass` (kGrowth: round r uses query kGrowth + r - 1).
  void begin(int query) {
    if (host_) {
      glFinish();
      t0_ = Clock::now();
    } else {
      glBeginQuery(GL_TIME_ELAPSED, queries_[query]);
    }
    used_ = std::max(used_, query + 1);
  }
  void end(int query) {
    if (host_) {
      glFinish();
      host_ms_[std::min(query, int(kGrowth))] += ms_since(t0_);
    } else {
      glEndQuery(GL_TIME_ELAPSED);
    }
  }
  // Milliseconds of pass 1, pass 2 and growth (waits for the GPU).
  std::array<double, 3> read() const {
    if (host_) return host_ms_;
    std::array<double, 3> ms{};
    for (int q = 0; q < used_; ++q) {
      GLuint64 ns = 0;
      glGetQueryObjectui64v(queries_[q], GL_QUERY_RESULT, &ns);
      ms[std::min(q, int(kGrowth))] += double(ns) * 1e-6;
    }
    return ms;
  }

 private:
  const GLuint* queries_;
  bool host_;
  int used_ = 0;
  Clock::time_point t0_;
  std::array<double, 3> host_ms_{};
};

class GlRenderer final : public Renderer {
 public:
  GlRenderer(std::unique_ptr<gl::EglContext> context, const GlOptions& options)
      : context_(std::move(context)), options_(options) {
    context_->make_current();
    const std::string r = gl_string(GL_RENDERER);
    renderer_ = r + ", OpenGL " + gl_string(GL_VERSION) + " (" + context_->platform() + ")";
    host_timing_ =
        r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos;
    glCreateBuffers(1, &params_);
    glNamedBufferStorage(params_, sizeof(FrameParams), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glCreateBuffers(1, &counters_);
    glNamedBufferStorage(counters_, 2 * ISOCAST_COUNTER_COUNT * sizeof(std::uint32_t), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
    glCreateQueries(GL_TIME_ELAPSED, kQueries, queries_);
    // What the pyramid's binding holds when skipping is off: the kernels never read it then.
    const std::uint32_t zero = 0;
    glCreateBuffers(1, &no_pyramid_);
    glNamedBufferStorage(no_pyramid_, sizeof zero, &zero, 0);
    context_->release();
  }

  ~GlRenderer() override {
    std::lock_guard<std::mutex> lock(mutex_);
    context_->make_current();
    programs_.clear();
    volume_.texture.reset();
    if (volume_.pyramid) glDeleteBuffers(1, &volume_.pyramid);
    staged_.texture.reset();
    glDeleteBuffers(1, &no_pyramid_);
    release_images();
    if (aux_) glDeleteBuffers(1, &aux_);
    if (aux_stage_) glDeleteBuffers(1, &aux_stage_);
    glDeleteBuffers(1, &params_);
    glDeleteBuffers(1, &counters_);
    if (growth_) glDeleteBuffers(1, &growth_);
    glDeleteQueries(kQueries, queries_);
  }

  Backend backend() const override { return Backend::Gl; }

  void set_options(const RendererOptions& options) override {
    check_gl_options(options.gl);
    std::lock_guard<std::mutex> lock(mutex_);
    options_ = options.gl;
  }

  void prefetch(const Volume& next) override {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = next;
  }

  Frame render(const Volume& volume, const Camera& camera,
               const RenderSettings& settings) override {
    // One frame at a time, from any thread: the context is current only inside render().
    validate_settings(volume, camera, settings);
    if (settings.part)
      throw InputError("distributed rendering (a part of the rays) runs on the cpu backend; "
                       "the gl backend draws whole volumes");
    std::lock_guard<std::mutex> lock(mutex_);
    Job job;
    job.settings = &settings;
    job.twopass = settings.method == Method::TwoPass;
    job.grow = runs_growth(settings);
    job.analyze = job.twopass && settings.analyze_aux;
    job.stats = options_.count_samples;
    // The exact intersection reads voxels (texelFetch), never the texture unit's filter.
    job.filtered = options_.hardware_filtering && settings.intersect == Intersect::Sampled;
    job.width = camera.width;
    job.height = camera.height;
    context_->make_current();
    struct Release {
      const gl::EglContext& c;
      ~Release() { c.release(); }
    } release{*context_};
    double upload_ms = 0;
    const gl::VolumeTexture& vt = texture_for(volume, upload_ms);
    job.params = make_frame_params(volume, camera, settings,
                                   job.filtered ? vt.value_scale() : 1.0);
    const std::array<int, 3>& grid = vt.brick_grid();
    const std::array<int, 3>& stride = vt.brick_stride();
    job.params.bricks = {grid[0], grid[1], grid[2], 0};
    job.params.brick_stride = {stride[0], stride[1], stride[2], 0};
    job.aux_width = job.params.image.z;
    job.aux_height = job.params.image.w;
    const SkipStats skip = pyramid_for(volume, settings, job.params);
    bind_frame(job, vt);

    PassTimer timer(queries_, host_timing_);
    if (job.twopass) {
      run_pass1(job, timer);
      if (job.analyze) start_analysis(job);
    }
    const int pass2 = run_pass2(job, timer);
    std::future<AuxAnalysis> analysis;
    double analysis_ms = 0;
    if (job.analyze) analysis = launch_analysis(job, analysis_ms);
    timer.end(pass2);  // after the analysis started: on llvmpipe this waits for pass 2
    GrowthStats growth;
    if (job.grow) growth = run_growth(job, timer);
    const double prefetch_ms = upload_pending(volume);  // while the GPU draws
    const std::array<double, 3> pass_ms = timer.read();  // waits for the GPU

    const auto read_start = Clock::now();
    Frame frame = read_back(job);
    const double read_ms = ms_since(read_start);

    FrameStats& s = frame.stats;
    s.upload_ms = upload_ms;
    s.prefetch_ms = prefetch_ms;
    s.backend = Backend::Gl;
    s.method = settings.method;
    s.intersect = settings.intersect;
    s.renderer = renderer_;
    s.volume = volume.source;
    s.width = job.width;
    s.height = job.height;
    s.n = job.twopass ? settings.n : 1;
    s.threads = 1;
    s.step = job.params.box_hi.w;
    s.bricks = vt.brick_count();
    s.skip = settings.skip;
    s.certified = job.twopass && settings.certify;
    s.skip_build_ms = skip.build_ms;
    s.skip_bytes = skip.bytes;
    if (job.stats) read_counters(s);
    // Pixel counts come from the class image, so they cost the GPU nothing.
    for (auto c : frame.pixel_class.pixels) s.classes[c < kPixelClassCount ? c : 0].pixels++;
    for (auto l : frame.layer.pixels) s.hit_pixels += l != kMissLayer;
    if (job.analyze) {
      const auto w0 = Clock::now();
      AnalysisStats a;
      a.aux = analysis.get();
      a.wait_ms = ms_since(w0);
      a.cpu_ms = analysis_ms;
      s.analysis = a;
    }
    s.pass1.time_ms = pass_ms[PassTimer::kPass1];
    s.pass2.time_ms = pass_ms[PassTimer::kPass2];
    growth.time_ms = pass_ms[PassTimer::kGrowth];
    s.growth.rounds = growth.rounds;
    s.growth.hits = growth.hits;
    s.growth.time_ms = growth.time_ms;
    // time_ms: the GPU time of the passes plus the host's readback and the analysis wait; not
    // the upload of a new volume nor shader compilation, which happen once.
    s.time_ms = s.pass1.time_ms + s.pass2.time_ms + s.growth.time_ms + read_ms +
                (s.analysis ? s.analysis->wait_ms : 0) + skip.build_ms + skip.upload_ms;
    return frame;
  }

 private:
  // What this frame paid for the pyramid: building it (on the CPU, into the volume's cache) and
  // uploading it, when the volume did not have them yet.
  struct SkipStats {
    double build_ms = 0, upload_ms = 0;
    std::uint64_t bytes = 0;
  };

  // The volume's min-max pyramid as a storage buffer, kept with its texture; the frame's skip
  // fields point into it.
  SkipStats pyramid_for(const Volume& volume, const RenderSettings& settings, FrameParams& params) {
    SkipStats st;
    if (!needs_pyramid(settings)) {
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ISOCAST_BIND_PYRAMID, no_pyramid_);
      return st;
    }
    bool built = false;
    const auto pyramid = cached_minmax_pyramid(volume, settings.skip_cells, 0, &built);
    if (built) st.build_ms = pyramid->build_ms;
    if (!volume_.pyramid || volume_.pyramid_cells != settings.skip_cells) {
      const auto t0 = Clock::now();
      if (volume_.pyramid) glDeleteBuffers(1, &volume_.pyramid);
      glCreateBuffers(1, &volume_.pyramid);
      glNamedBufferStorage(volume_.pyramid, GLsizeiptr(pyramid->bytes()), pyramid->words.data(), 0);
      volume_.pyramid_cells = settings.skip_cells;
      st.upload_ms = ms_since(t0);
    }
    set_skip_params(params, *pyramid, settings);
    if (options_.hardware_filtering && settings.intersect == Intersect::Sampled)
      params.skip.w |= ISOCAST_SKIP_FILTERED;
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ISOCAST_BIND_PYRAMID, volume_.pyramid);
    st.bytes = pyramid->bytes();
    return st;
  }

  // One frame's state between its steps.
  struct Job {
    const RenderSettings* settings = nullptr;
    FrameParams params;
    bool twopass = false, grow = false, analyze = false, stats = false, filtered = false;
    int width = 0, height = 0, aux_width = 0, aux_height = 0;
    GLuint pass1 = 0, pass2 = 0, grow_list = 0, grow_march = 0;  // programs
  };

  // The frame's constants, images, buffers and programs, bound where the kernels expect them.
  void bind_frame(Job& job, const gl::VolumeTexture& vt) {
    glNamedBufferSubData(params_, 0, sizeof job.params, &job.params);
    ensure_images(job.width, job.height);
    if (job.twopass) ensure_aux(std::size_t(job.aux_width) * std::size_t(job.aux_height));
    if (job.stats) {
      const std::uint32_t zero = 0;
      glClearNamedBufferData(counters_, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    }
    const bool hw = job.filtered;
    glBindBufferBase(GL_UNIFORM_BUFFER, ISOCAST_BIND_FRAME, params_);
    glBindTextureUnit(ISOCAST_UNIT_VOLUME, hw ? vt.filtered() : vt.exact());
    if (vt.brick_count() > 1)
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ISOCAST_BIND_BRICKS, vt.brick_offsets());
    glBindImageTexture(ISOCAST_IMAGE_COLOR, color_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    glBindImageTexture(ISOCAST_IMAGE_DEPTH, depth_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
    glBindImageTexture(ISOCAST_IMAGE_LAYER, layer_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R8I);
    glBindImageTexture(ISOCAST_IMAGE_CLASS, class_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R8UI);
    if (job.grow) {
      glBindImageTexture(ISOCAST_IMAGE_SEARCHED, searched_, 0, GL_FALSE, 0, GL_READ_WRITE,
                         GL_R32I);
      glBindImageTexture(ISOCAST_IMAGE_FOUND, found_, 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32I);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ISOCAST_BIND_GROWTH, growth_);
      glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, growth_);
    }
    if (job.twopass) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ISOCAST_BIND_AUX, aux_);
    if (job.stats) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, ISOCAST_BIND_COUNTERS, counters_);
    // Programs first: a first use compiles, which must not count as render time.
    job.pass1 = job.twopass ? program(Kernel::Pass1, vt, job) : 0;
    job.pass2 = program(job.twopass ? Kernel::Pass2 : Kernel::Baseline, vt, job);
    job.grow_list = job.grow ? program(Kernel::GrowList, vt, job) : 0;
    job.grow_march = job.grow ? program(Kernel::Grow, vt, job) : 0;
  }

  // Pass 1: T's rays.
  void run_pass1(const Job& job, PassTimer& timer) {
    timer.begin(PassTimer::kPass1);
    glUseProgram(job.pass1);
    glDispatchCompute(groups(job.aux_width), groups(job.aux_height), 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    timer.end(PassTimer::kPass1);
  }

  // The adaptive n's readback (algorithm.md §3): T is copied on the GPU into a persistently
  // mapped buffer (the buffer-object form of a PBO) behind a fence, so the CPU can read it as
  // soon as pass 1 is done, while pass 2 still runs.
  void start_analysis(const Job& job) {
    glCopyNamedBufferSubData(
        aux_, aux_stage_, 0, 0,
        GLsizeiptr(std::size_t(job.aux_width) * job.aux_height * sizeof(AuxTexel)));
    aux_fence_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    glFlush();
  }

  // Pass 2 from T, or the baseline's one pass (its samples are counted as pass 1's). Returns
  // the timer's pass, for the caller to end.
  int run_pass2(const Job& job, PassTimer& timer) {
    const int pass = job.twopass ? PassTimer::kPass2 : PassTimer::kPass1;
    timer.begin(pass);
    glUseProgram(job.pass2);
    glDispatchCompute(groups(job.width), groups(job.height), 1);
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT |
                    GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    glFlush();
    return pass;
  }

  // The analysis runs on a worker thread while the GPU draws pass 2 and this thread goes on to
  // growth and the readback; the frame pays only for what is left when both are done.
  std::future<AuxAnalysis> launch_analysis(const Job& job, double& analysis_ms) {
    GLenum waited = GL_TIMEOUT_EXPIRED;
    while (waited == GL_TIMEOUT_EXPIRED)  // pass 1 and the copy, however long they take
      waited = glClientWaitSync(aux_fence_, GL_SYNC_FLUSH_COMMANDS_BIT, 1000000000);
    glDeleteSync(aux_fence_);
    if (waited == GL_WAIT_FAILED) throw std::runtime_error("OpenGL: waiting for T's copy failed");
    const auto* staged = static_cast<const AuxTexel*>(aux_stage_map_);
    const int aw = job.aux_width, ah = job.aux_height;
    return std::async(std::launch::async, [staged, aw, ah, &analysis_ms] {
      const auto a0 = Clock::now();
      AuxAnalysis a = analyze_texels(staged, aw, ah);
      analysis_ms = ms_since(a0);
      return a;
    });
  }

  // Growth (src/cpu/growth.h): rounds until one finds nothing. A round lists its candidates
  // over the image, then marches them in an indirect dispatch over that list. Its two counts
  // are read back, a wait of a few microseconds on a GPU, to know whether to run the next.
  GrowthStats run_growth(const Job& job, PassTimer& timer) {
    static constexpr std::uint32_t kHeader[ISOCAST_GROWTH_HEADER_WORDS] = {0, 0, 0, 1, 1, 0, 0, 0};
    GrowthStats g;
    const GLint list_round = glGetUniformLocation(job.grow_list, "u_round");
    const GLint march_round = glGetUniformLocation(job.grow_march, "u_round");
    std::uint32_t found[2] = {1, 0};  // this round's hits and candidates
    for (int round = 1; found[0] > 0 && round <= ISOCAST_GROWTH_MAX_ROUNDS; ++round) {
      glNamedBufferSubData(growth_, 0, sizeof kHeader, kHeader);
      glProgramUniform1i(job.grow_list, list_round, round);
      glProgramUniform1i(job.grow_march, march_round, round);
      timer.begin(PassTimer::kGrowth + round - 1);
      glUseProgram(job.grow_list);
      glDispatchCompute(groups(job.width), groups(job.height), 1);
      glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT);
      glUseProgram(job.grow_march);
      glDispatchComputeIndirect(ISOCAST_GROWTH_DISPATCH_WORD * sizeof(std::uint32_t));
      glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT |
                      GL_TEXTURE_UPDATE_BARRIER_BIT);
      timer.end(PassTimer::kGrowth + round - 1);
      glGetNamedBufferSubData(growth_, 0, sizeof found, found);
      g.hits += found[0];
      if (found[1] > 0) g.rounds = round;  // as the CPU counts: rounds that marched a pixel
    }
    return g;
  }

  // The frame's images, and T's depth and layers, from the GPU.
  Frame read_back(const Job& job) {
    const int width = job.width, height = job.height;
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
    if (job.twopass) {
      std::vector<AuxTexel> t(std::size_t(job.aux_width) * std::size_t(job.aux_height));
      glGetNamedBufferSubData(aux_, 0, GLsizeiptr(t.size() * sizeof(AuxTexel)), t.data());
      frame.aux_depth = Image<float>(job.aux_width, job.aux_height);
      frame.aux_layer = Image<std::int8_t>(job.aux_width, job.aux_height);
      for (std::size_t i = 0; i < t.size(); ++i) {
        frame.aux_depth.pixels[i] = t[i].depth;
        frame.aux_layer.pixels[i] = texel_layer(t[i]);
      }
    }
    if (const GLenum e = glGetError(); e != GL_NO_ERROR)
      throw std::runtime_error("OpenGL error " + std::to_string(e) + " in the GL renderer");
    return frame;
  }

  // The stats variant's 64-bit counters, as (low, high) words.
  void read_counters(FrameStats& s) {
    std::uint32_t words[2 * ISOCAST_COUNTER_COUNT] = {};
    glGetNamedBufferSubData(counters_, 0, sizeof words, words);
    auto counter = [&](int c) {
      return std::uint64_t(words[2 * c]) | (std::uint64_t(words[2 * c + 1]) << 32);
    };
    s.pass1.samples = counter(ISOCAST_COUNTER_PASS1);
    s.pass2.samples = counter(ISOCAST_COUNTER_PASS2);
    s.samples_shading = counter(ISOCAST_COUNTER_SHADING);
    s.skip_cells_visited = counter(ISOCAST_COUNTER_CELLS);
    s.pass1.cells = counter(ISOCAST_COUNTER_CELLS_PASS1);
    s.pass1.reads = counter(ISOCAST_COUNTER_READS_PASS1);
    s.beam_steps = counter(ISOCAST_COUNTER_BEAM_STEPS);
    s.beam_cells = counter(ISOCAST_COUNTER_BEAM_CELLS);
    s.pass2.reads = counter(ISOCAST_COUNTER_READS) - s.pass1.reads;
    s.pass1.cell_tests = counter(ISOCAST_COUNTER_TESTS_PASS1);
    s.pass2.cell_tests = counter(ISOCAST_COUNTER_TESTS) - s.pass1.cell_tests;
    s.certified_pixels = counter(ISOCAST_COUNTER_CERTIFIED);
    s.corrected_pixels = counter(ISOCAST_COUNTER_CORRECTED);
    for (int c = 0; c < kPixelClassCount; ++c)
      s.fallback_pixels[c] = counter(ISOCAST_COUNTER_FALLBACK + c);
    s.growth.pixels = counter(ISOCAST_COUNTER_GROWN);
    for (int c = 0; c < kPixelClassCount; ++c)
      s.classes[c].samples = counter(ISOCAST_COUNTER_CLASS_SAMPLES + c);
    // Two-pass's pass-1 rays are the Traced class's samples, as on the CPU.
    if (s.method == Method::TwoPass)
      s.classes[int(PixelClass::Traced)].samples += s.pass1.samples + s.pass1.reads;
  }

  // The volume's texture, kept while the volume lives (keyed by its cache's identity) and
  // uploaded again for another volume or brick size.
  // upload_ms: the upload's time (glFinish'ed), 0 when the texture was there.
  // The texture prefetched for it (upload_pending) is taken over.
  const gl::VolumeTexture& texture_for(const Volume& volume, double& upload_ms) {
    if (holds(volume_, volume)) return *volume_.texture;
    volume_.texture.reset();  // free the old one first: two large volumes may not fit together
    if (volume_.pyramid) glDeleteBuffers(1, &volume_.pyramid), volume_.pyramid = 0;
    if (holds(staged_, volume)) {
      volume_ = std::move(staged_);
      staged_ = {};
      return *volume_.texture;
    }
    staged_.texture.reset();
    const auto t0 = Clock::now();
    volume_.texture = gl::VolumeTexture::upload(volume, options_.max_brick_size);
    glFinish();
    upload_ms = ms_since(t0);
    volume_.identity = volume.cache_identity();
    volume_.brick_size = options_.max_brick_size;
    return *volume_.texture;
  }

  GLuint program(Kernel k, const gl::VolumeTexture& vt, const Job& job) {
    std::vector<std::string> defines;
    defines.push_back(k == Kernel::Baseline   ? "ISOCAST_METHOD_BASELINE 1"
                      : k == Kernel::Pass1    ? "ISOCAST_METHOD_PASS1 1"
                      : k == Kernel::Pass2    ? "ISOCAST_METHOD_PASS2 1"
                      : k == Kernel::GrowList ? "ISOCAST_METHOD_GROW_LIST 1"
                                              : "ISOCAST_METHOD_GROW 1");
    if (k == Kernel::Pass1) defines.push_back("ISOCAST_RECORD_CROSSINGS 1");
    if (k == Kernel::Pass2 && job.grow) defines.push_back("ISOCAST_GROWTH 1");
    if (job.stats) defines.push_back("ISOCAST_STATS 1");
    if (job.filtered)
      defines.push_back("ISOCAST_HW_LINEAR 1");
    else if (vt.fetch() == gl::VolumeTexture::Fetch::UInt)
      defines.push_back("ISOCAST_VOLUME_UINT 1");
    else if (vt.fetch() == gl::VolumeTexture::Fetch::Int)
      defines.push_back("ISOCAST_VOLUME_INT 1");
    if (vt.brick_count() > 1) defines.push_back("ISOCAST_BRICKED 1");
    std::string key;
    for (const auto& d : defines) key += d + ";";
    auto it = programs_.find(key);
    if (it == programs_.end()) {
      std::vector<std::string> files = {"shim.h",          "contract.h",       "gl_volume.glsl",
                                        "gpu_sampling.glsl",
                                        "kernel_lattice.glsl", "kernel_pixel.glsl", "kernel_ray.glsl",
                                        "kernel_walk.glsl",
                                        "kernel_march.glsl",   "kernel_exact.glsl",
                                        "kernel_beam.glsl"};
      if (k == Kernel::Pass2) files.push_back("kernel_twopass.glsl");
      files.push_back("raycast.comp");
      it = programs_.emplace(key, gl::ShaderProgram::compute(defines, files)).first;
    }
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
    glNamedBufferStorage(growth_,
                         GLsizeiptr((ISOCAST_GROWTH_HEADER_WORDS + std::size_t(w) * h) *
                                    sizeof(std::uint32_t)),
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

  // What the renderer keeps of the volume it last rendered.
  struct VolumeResources {
    std::weak_ptr<const VolumeCache> identity;
    int brick_size = 0;
    std::unique_ptr<gl::VolumeTexture> texture;
    GLuint pyramid = 0;  // the min-max pyramid of cells pyramid_cells, a storage buffer
    std::vector<int> pyramid_cells;
  };

  bool holds(const VolumeResources& r, const Volume& volume) const {
    return r.texture && r.identity.lock().get() == &volume.cache() &&
           r.brick_size == options_.max_brick_size;
  }

  // Uploads the volume given to prefetch() into the second texture, unless it is the one being
  // drawn or is there already; returns the host's time for it (not glFinish'ed: the copy runs
  // beside the dispatched passes). Beside the current texture it may not fit: then the frame
  // that draws it uploads it, after freeing this one, and says why if it still does not fit.
  double upload_pending(const Volume& drawn) {
    if (pending_.empty()) return 0;
    const Volume next = std::exchange(pending_, Volume());
    if (&next.cache() == &drawn.cache() || holds(staged_, next)) return 0;
    staged_.texture.reset();
    const auto t0 = Clock::now();
    try {
      staged_.texture = gl::VolumeTexture::upload(next, options_.max_brick_size);
    } catch (const InputError&) {
      return ms_since(t0);
    }
    staged_.identity = next.cache_identity();
    staged_.brick_size = options_.max_brick_size;
    return ms_since(t0);
  }

  std::unique_ptr<gl::EglContext> context_;  // first member: destroyed last
  std::mutex mutex_;
  GlOptions options_;
  std::string renderer_;
  std::map<std::string, gl::ShaderProgram> programs_;
  VolumeResources volume_;
  VolumeResources staged_;  // the texture of the volume given to prefetch(), uploaded ahead
  Volume pending_;          // that volume, until the next render() uploads it
  // Timer queries: pass 1, pass 2, then one per growth round.
  static constexpr int kQueries = 2 + ISOCAST_GROWTH_MAX_ROUNDS;
  GLuint params_ = 0, counters_ = 0, aux_ = 0, growth_ = 0, queries_[kQueries] = {};
  GLuint aux_stage_ = 0;  // T's copy for the CPU analysis, mapped at aux_stage_map_
  GLuint no_pyramid_ = 0;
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
  check_gl_options(options);
  return std::make_unique<GlRenderer>(gl::EglContext::create(), options);
}

}  // namespace isocast
