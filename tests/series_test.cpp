// Volumes over time: the readers' 4-D paths (NIfTI dim[4], NRRD's time axis) on files written
// here, series of files, the streaming cache (its limit counted), and the time sequence, whose
// every step is the step rendered alone and certified-exact against the full traversal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "frame_checks.h"
#include "io_fixtures.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/histogram.h"
#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"
#endif
#include "isocast/io.h"
#include "isocast/sequence.h"
#include "isocast/series.h"

namespace isocast {
namespace {

namespace fs = std::filesystem;
using test::error_of;
using test::temp_path;
using test::write_file;

constexpr std::int64_t kNx = 3, kNy = 4, kNz = 5, kNt = 6;
constexpr std::size_t kStep = std::size_t(kNx * kNy * kNz);

// Voxel (i, j, k) of step t: distinct across steps.
std::vector<std::int16_t> series_values() {
  std::vector<std::int16_t> v(kStep * kNt);
  for (std::size_t n = 0; n < v.size(); ++n) v[n] = std::int16_t(int(n % kStep) * 3 + int(n / kStep) * 1000 - 500);
  return v;
}

void expect_step(const Volume& v, std::int64_t t, const std::vector<std::int16_t>& values) {
  ASSERT_EQ(v.dims(), (Dims{kNx, kNy, kNz}));
  ASSERT_EQ(v.type(), ScalarType::Int16);
  EXPECT_EQ(std::memcmp(v.data(), values.data() + std::size_t(t) * kStep, kStep * 2), 0)
      << "step " << t;
}

std::string nrrd_4d(const std::string& extra, const std::string& encoding,
                    std::int64_t steps = kNt) {
  return "NRRD0005\ntype: int16\ndimension: 4\nsizes: 3 4 5 " + std::to_string(steps) +
         "\nendian: little\nencoding: " + encoding + "\n" + extra + "\n";
}

TEST(Series, Nifti4dReadsEveryStepWholeAndAsABox) {
  const std::vector<std::int16_t> values = series_values();
  for (const std::string name : {"t4d.nii", "t4d.nii.gz"}) {
    const std::string path = temp_path(name);
    test::write_nifti(path, {kNx, kNy, kNz, kNt}, DT_INT16, values.data(), 1,
                      [](nifti_image& nim) { nim.dt = nim.pixdim[4] = 0.5f; });
    const VolumeHeader h = read_volume_header(path);
    EXPECT_EQ(h.dims, (Dims{kNx, kNy, kNz}));
    EXPECT_EQ(h.time_steps, kNt);
    EXPECT_FLOAT_EQ(float(h.time_spacing), 0.5f);
    for (std::int64_t t = 0; t < kNt; ++t) {
      LoadOptions o;
      o.time_step = t;
      expect_step(load_volume(path, o), t, values);
      o.region = VoxelBox{{1, 2, 3}, {2, 1, 2}};
      const Volume box = load_volume(path, o);
      ASSERT_EQ(box.dims(), (Dims{2, 1, 2}));
      EXPECT_EQ(box.value(1, 0, 1), values[std::size_t(t) * kStep + (4 * kNy + 2) * kNx + 2]);
    }
    LoadOptions past;
    past.time_step = kNt;
    const std::string msg = error_of([&] { load_volume(path, past); });
    EXPECT_NE(msg.find(path + ": has no time step 6: it holds 6 steps, 0..5"), std::string::npos)
        << msg;
  }
  // A 3-D file holds step 0 only.
  test::write_nifti(temp_path("t3d.nii"), {kNx, kNy, kNz}, DT_INT16, values.data(), 1);
  LoadOptions one;
  one.time_step = 1;
  const std::string msg = error_of([&] { load_volume(temp_path("t3d.nii"), one); });
  EXPECT_NE(msg.find("holds one (a 3-D volume), step 0"), std::string::npos) << msg;
  // Five dimensions are refused by name.
  test::write_nifti(temp_path("t5d.nii"), {kNx, kNy, kNz, 2, 3}, DT_INT16, values.data(), 1);
  const std::string msg5 = error_of([&] { load_volume(temp_path("t5d.nii")); });
  EXPECT_NE(msg5.find("more than 4 dimensions (dim[5] = 3)"), std::string::npos) << msg5;
}

TEST(Series, Nrrd4dTimeAxisRawAndGzip) {
  const std::vector<std::int16_t> values = series_values();
  const std::string data = test::bytes_of(values);
  const std::string kinds = "kinds: domain domain domain time\nspacings: 1 1 2 0.25\n";
  write_file(temp_path("t4d.nrrd"), nrrd_4d(kinds, "raw") + data);
  write_file(temp_path("t4dz.nrrd"), nrrd_4d(kinds, "gzip") + test::compress(data, true));
  // Space directions with 'none' for the time axis, and no kinds: the last axis is time.
  write_file(temp_path("t4dd.nrrd"),
             nrrd_4d("space: RAS\nspace directions: (1,0,0) (0,1,0) (0,0,2) none\n", "raw") +
                 data);
  for (const std::string name : {"t4d.nrrd", "t4dz.nrrd", "t4dd.nrrd"}) {
    const std::string path = temp_path(name);
    const VolumeHeader h = read_volume_header(path);
    EXPECT_EQ(h.time_steps, kNt) << name;
    EXPECT_NEAR(h.geometry.spacing.z, 2, 1e-12) << name;
    for (std::int64_t t = 0; t < kNt; ++t) {
      LoadOptions o;
      o.time_step = t;
      expect_step(load_volume(path, o), t, values);
    }
  }
  EXPECT_DOUBLE_EQ(read_volume_header(temp_path("t4d.nrrd")).time_spacing, 0.25);
  // A vector per voxel first, or a 4th axis with a direction, is not a time series.
  write_file(temp_path("rgb4d.nrrd"), nrrd_4d("kinds: RGB-color domain domain domain\n", "raw"));
  std::string msg = error_of([&] { load_volume(temp_path("rgb4d.nrrd")); });
  EXPECT_NE(msg.find("axis 0 is of kind 'rgb-color'"), std::string::npos) << msg;
  write_file(temp_path("vec4d.nrrd"), nrrd_4d("kinds: domain domain domain 3-vector\n", "raw"));
  msg = error_of([&] { load_volume(temp_path("vec4d.nrrd")); });
  EXPECT_NE(msg.find("axis 3 is of kind '3-vector'"), std::string::npos) << msg;
}

TEST(Series, HostileTimeHeadersAreRefused) {
  const std::string data = test::bytes_of(series_values());
  // An absurd step count: more bytes than 64 bits count, or than the file holds.
  write_file(temp_path("absurd.nrrd"), nrrd_4d("", "raw", 9223372036854775807LL) + data);
  std::string msg = error_of([&] { load_volume(temp_path("absurd.nrrd")); });
  EXPECT_NE(msg.find("absurd number of time steps"), std::string::npos) << msg;
  write_file(temp_path("many.nrrd"), nrrd_4d("", "raw", 1000000) + data);
  msg = error_of([&] { load_volume(temp_path("many.nrrd")); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  // A truncated last step is refused whichever step is read, raw or gzip, NRRD or NIfTI.
  const std::string short_data = data.substr(0, data.size() - 7);
  write_file(temp_path("short.nrrd"), nrrd_4d("", "raw") + short_data);
  write_file(temp_path("shortz.nrrd"),
             nrrd_4d("", "gzip") + test::compress(short_data, true));
  const std::vector<std::int16_t> values = series_values();
  test::write_nifti(temp_path("short.nii"), {kNx, kNy, kNz, kNt}, DT_INT16, values.data(), 1);
  fs::resize_file(temp_path("short.nii"), fs::file_size(temp_path("short.nii")) - 7);
  for (const std::string name : {"short.nrrd", "short.nii"}) {
    const std::string err = error_of([&] { load_volume(temp_path(name)); });
    EXPECT_NE(err.find("truncated"), std::string::npos) << name << ": " << err;
  }
  // A gzip stream's end is known only by inflating it: the last step's read finds it short.
  LoadOptions last;
  last.time_step = kNt - 1;
  const std::string err = error_of([&] { load_volume(temp_path("shortz.nrrd"), last); });
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
}

// Files t1..t12 of one grid, written out of order; the pattern and the folder both give them in
// natural order.
std::vector<std::string> write_file_series(const std::string& dir, int count) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::string> files;
  for (int t = 1; t <= count; ++t) {
    Volume v = Volume::allocate({kNx, kNy, kNz}, ScalarType::Int16);
    for (std::size_t n = 0; n < kStep; ++n) v.as<std::int16_t>()[n] = std::int16_t(100 * t + int(n));
    Geometry g;
    g.spacing = {0.5, 0.5, 1.5};
    v.set_geometry(g);
    files.push_back(dir + "/phase_t" + std::to_string(t) + ".nrrd");
    write_nrrd(v, files.back(), t % 2 == 0);
  }
  write_file(dir + "/notes.txt", "not a volume, ignored in a folder\n");
  return files;
}

TEST(Series, FilesInNaturalOrderFromAPatternOrAFolder) {
  const std::string dir = temp_path("series_files");
  const std::vector<std::string> files = write_file_series(dir, 12);
  for (const std::string& spec : {dir + "/phase_t*.nrrd", dir}) {
    const VolumeSeries s = VolumeSeries::open(spec);
    ASSERT_EQ(s.steps(), 12) << spec;
    for (std::int64_t t = 0; t < 12; ++t) {
      EXPECT_EQ(s.step_source(t), files[std::size_t(t)]);
      EXPECT_EQ(s.load(t).value(0, 0, 0), 100 * (t + 1)) << spec << " step " << t;
    }
  }
  EXPECT_TRUE(natural_less("t2", "t10"));
  EXPECT_FALSE(natural_less("t10", "t2"));
  EXPECT_TRUE(natural_less("a9b", "a10"));
  EXPECT_TRUE(natural_less("x1y2", "x1y10"));
  EXPECT_FALSE(natural_less("same", "same"));
  const std::string none = error_of([&] { VolumeSeries::open(dir + "/nothing_*.nrrd"); });
  EXPECT_NE(none.find("no file matches"), std::string::npos) << none;
}

TEST(Series, AStepThatDiffersIsRefusedNamingItsFile) {
  const std::string dir = temp_path("series_differs");
  const std::vector<std::string> files = write_file_series(dir, 4);
  Volume bigger = Volume::allocate({kNx + 1, kNy, kNz}, ScalarType::Int16);
  write_nrrd(bigger, files[2]);
  std::string msg = error_of([&] { VolumeSeries::open(dir); });
  EXPECT_NE(msg.find(files[2] + ": its dimensions 4x4x5 differ from 3x4x5 of " + files[0]),
            std::string::npos)
      << msg;
  Volume spaced = Volume::allocate({kNx, kNy, kNz}, ScalarType::Int16);
  Geometry g;
  g.spacing = {0.5, 0.6, 1.5};
  spaced.set_geometry(g);
  write_nrrd(spaced, files[2]);
  msg = error_of([&] { VolumeSeries::open(dir + "/*.nrrd"); });
  EXPECT_NE(msg.find(files[2] + ": its spacing 0.6 along axis 1 differs from 0.5"),
            std::string::npos)
      << msg;
  // A 4-D file is not one step of a series.
  write_file(files[2], nrrd_4d("", "raw") + test::bytes_of(series_values()));
  msg = error_of([&] { VolumeSeries::open(dir); });
  EXPECT_NE(msg.find(files[2] + ": holds 6 time steps"), std::string::npos) << msg;
}

// The cache holds at most its limit (a step being read counts), hands out every step's voxels
// as a read of it alone, whatever the order asked, and refuses a limit below one step.
TEST(Series, StreamStaysUnderItsLimit) {
  const std::string dir = temp_path("series_stream");
  write_file_series(dir, 12);
  const VolumeSeries s = VolumeSeries::open(dir);
  const std::size_t step_bytes = kStep * 2;
  for (const int ahead : {0, 1, 4}) {
    StreamOptions o;
    o.memory_limit = step_bytes * 5 / 2;  // room for two steps
    o.read_ahead = ahead;
    o.loop = true;
    StepStream stream(s, o);
    std::mt19937 rng(ahead);
    std::vector<std::int64_t> order;
    for (int t = 0; t < 30; ++t) order.push_back(t % 12);
    for (int t = 0; t < 12; ++t) order.push_back(std::int64_t(rng() % 12));
    for (std::int64_t t : order) {
      const StreamedStep got = stream.get(t);
      ASSERT_EQ(got.step, t);
      const Volume alone = s.load(t);
      ASSERT_EQ(std::memcmp(got.volume.data(), alone.data(), step_bytes), 0) << "step " << t;
      EXPECT_LE(stream.stats().held_bytes, o.memory_limit);
    }
    const StreamStats st = stream.stats();
    EXPECT_LE(st.peak_bytes, o.memory_limit) << "read ahead " << ahead;
    EXPECT_LE(st.peak_steps, 2);
    EXPECT_GE(st.reads, 12u);
    if (ahead > 0) {
      EXPECT_GT(st.hits, 0u) << "read ahead " << ahead;
    }
  }
  StreamOptions tiny;
  tiny.memory_limit = step_bytes - 1;
  const std::string msg = error_of([&] { StepStream stream(s, tiny); });
  EXPECT_NE(msg.find("a step's voxels need 120 bytes"), std::string::npos) << msg;
  EXPECT_NE(msg.find("over the memory limit of 119 bytes"), std::string::npos) << msg;
}

// Played in order, the steps behind go and their buffers take the next steps' voxels; each
// step is still its own read. Looping over a series that fits, nothing is dropped: the second
// pass reads nothing.
TEST(Series, StreamReusesTheBuffersOfStepsPlayed) {
  const std::string dir = temp_path("series_reuse");
  write_file_series(dir, 12);
  const VolumeSeries s = VolumeSeries::open(dir);
  {
    StepStream stream(s, StreamOptions{});
    for (std::int64_t t = 0; t < 12; ++t) {
      const StreamedStep got = stream.get(t);
      const Volume alone = s.load(t);
      ASSERT_EQ(std::memcmp(got.volume.data(), alone.data(), kStep * 2), 0) << "step " << t;
    }
    const StreamStats st = stream.stats();
    EXPECT_GE(st.reused, 6u) << "of " << st.reads << " reads";
    EXPECT_LE(st.peak_steps, 4);
  }
  StreamOptions looped;
  looped.loop = true;
  StepStream stream(s, looped);
  for (std::int64_t t = 0; t < 24; ++t) stream.get(t % 12);
  EXPECT_EQ(stream.stats().reads, 12u);
  EXPECT_EQ(stream.stats().reused, 0u);
}

TEST(Series, AStepThatFailsToReadIsReportedWhenAskedFor) {
  const std::string dir = temp_path("series_broken");
  const std::vector<std::string> files = write_file_series(dir, 5);
  const VolumeSeries s = VolumeSeries::open(dir);
  write_file(files[3], "NRRD0004\ncorrupt");  // after opening: the header check passed
  StreamOptions o;
  o.read_ahead = 2;
  StepStream stream(s, o);
  EXPECT_EQ(stream.get(0).volume.value(0, 0, 0), 100);
  EXPECT_EQ(stream.get(2).volume.value(0, 0, 0), 300);
  const std::string msg = error_of([&] { stream.get(3); });
  EXPECT_NE(msg.find(files[3]), std::string::npos) << msg;
  EXPECT_EQ(stream.get(4).volume.value(0, 0, 0), 500);
}

// The balloon grows: each step's silhouette is the sphere of its radius (within a voxel), the
// streamed sequence draws each step as rendering it alone does, bit for bit, and certified
// two-pass (the default) loses no pixel of the full traversal on any step.
TEST(Series, TimeSequenceIsEachStepExactly) {
  constexpr int kSize = 40, kSteps = 5, kPixels = 96;
  const VolumeSeries series = builtin_series("balloon", kSize, kSteps);
  ASSERT_EQ(series.steps(), kSteps);
  auto renderer = make_cpu_renderer({});
  SequenceSpec spec;
  spec.kind = SequenceKind::Time;
  spec.frames = kSteps;
  spec.series = &series;
  spec.camera = test::view(30, 20, kPixels, true);
  spec.surfaces = {{0.0, {0.6f, 0.85f, 0.7f, 1}}};
  SequenceOptions opts;
  opts.compare_baseline = true;
  std::vector<Frame> streamed;
  opts.on_frame = [&](const SequenceFrame&, const Frame& f) { streamed.push_back(f); };
  const std::vector<SequenceFrame> frames = run_sequence(*renderer, spec, opts);
  ASSERT_EQ(frames.size(), std::size_t(kSteps));
  std::uint64_t last_hits = 0;
  for (int t = 0; t < kSteps; ++t) {
    const SequenceFrame& f = frames[std::size_t(t)];
    EXPECT_EQ(f.time_step, t);
    ASSERT_TRUE(f.stats.comparison);
    EXPECT_EQ(f.stats.comparison->fidelity.wrong_pixels, 0u) << "step " << t;
    // The series' fast steps are make_builtin's voxels; rendered alone, with the same settings
    // and the controller's n of that frame, they give the streamed frame.
    const Volume v = series.load(t);
    const Volume made = make_builtin("balloon", kSize, double(t) / kSteps).volume;
    ASSERT_EQ(std::memcmp(v.data(), made.data(), v.byte_size()), 0) << "step " << t;
    RenderSettings s;
    s.surfaces = spec.surfaces;
    s.method = f.stats.method;
    s.n = f.stats.n;
    const Frame alone = renderer->render(v, make_orbit_camera(v, spec.camera), s);
    test::expect_same_image(streamed[std::size_t(t)], alone, "step " + std::to_string(t));
    // The orthographic silhouette is the disc of radius r, within half a pixel of its rim.
    const double r = (0.15 + 0.25 * double(t) / kSteps) * kSize, pi = 3.14159265358979;
    const Camera cam = make_orbit_camera(v, spec.camera);
    const double rim = r / (2 * cam.half_height / kPixels);  // in pixels
    EXPECT_NEAR(double(f.stats.hit_pixels), pi * rim * rim, pi * rim) << "step " << t;
    EXPECT_GT(f.stats.hit_pixels, last_hits);
    last_hits = f.stats.hit_pixels;
  }
  // Frames past the last step need --loop.
  spec.frames = kSteps + 1;
  const std::string msg = error_of([&] { run_sequence(*renderer, spec, opts); });
  EXPECT_NE(msg.find("play it in a loop"), std::string::npos) << msg;
  spec.loop = true;
  opts.compare_baseline = false;
  opts.on_frame = {};
  EXPECT_EQ(run_sequence(*renderer, spec, opts).back().time_step, 0);
}

// On GL, a step given to prefetch() is uploaded by the frame before it, after that frame's
// passes are dispatched; the frame that draws it uploads nothing and draws what a renderer that
// uploads it then draws, bricked or not. A prefetched volume that is not drawn next changes
// nothing. The time sequence prefetches each next step it has read.
TEST(Series, GlDrawsPrefetchedStepsAsUploadedOnes) {
#ifndef ISOCAST_HAS_GL
  GTEST_SKIP() << "built without the GL backend";
#else
  std::string why;
  if (!gl_available(&why)) GTEST_SKIP() << "no OpenGL 4.5 context: " << why;
  constexpr int kSize = 24, kSteps = 4;
  const VolumeSeries series = builtin_series("balloon", kSize, kSteps);
  std::vector<Volume> steps;
  for (int t = 0; t < kSteps; ++t) steps.push_back(series.load(t));
  RenderSettings s;
  s.surfaces = {{0.0, {0.6f, 0.85f, 0.7f, 1}}};
  const Camera cam = make_orbit_camera(steps[0], test::view(30, 20, 48));
  for (const int brick : {0, 16}) {
    GlOptions o;
    o.max_brick_size = brick;
    auto ahead = make_gl_renderer(o), plain = make_gl_renderer(o);
    const auto draw = [&](int t, const std::string& what) {
      const Frame a = ahead->render(steps[std::size_t(t)], cam, s);
      const Frame b = plain->render(steps[std::size_t(t)], cam, s);
      test::expect_same_frame(a, b, what);
      EXPECT_GT(a.stats.hit_pixels, 0u) << what;
      return a.stats;
    };
    for (int t = 0; t < kSteps; ++t) {
      const std::string what = "bricks of " + std::to_string(brick) + ", step " + std::to_string(t);
      if (t + 1 < kSteps) ahead->prefetch(steps[std::size_t(t) + 1]);
      const FrameStats st = draw(t, what);
      EXPECT_EQ(st.upload_ms > 0, t == 0) << what;  // later steps were uploaded ahead
      EXPECT_EQ(st.prefetch_ms > 0, t + 1 < kSteps) << what;
    }
    ahead->prefetch(steps[3]);  // the volume being drawn: nothing to upload
    EXPECT_EQ(draw(3, "the drawn step prefetched").prefetch_ms, 0);
    ahead->prefetch(steps[0]);  // then another step is drawn: it is uploaded as usual
    const FrameStats st = draw(3, "step 0 prefetched");
    EXPECT_GT(st.prefetch_ms, 0) << "step 0 prefetched";
    EXPECT_GT(draw(1, "step 1 after step 0 was prefetched").upload_ms, 0);
  }
  auto gl = make_gl_renderer({});
  SequenceSpec spec;
  spec.kind = SequenceKind::Time;
  spec.frames = kSteps;
  spec.series = &series;
  spec.camera = test::view(30, 20, 48);
  spec.surfaces = s.surfaces;
  SequenceOptions opts;
  opts.n = 3;
  std::vector<Frame> streamed;
  opts.on_frame = [&](const SequenceFrame&, const Frame& f) { streamed.push_back(f); };
  run_sequence(*gl, spec, opts);
  auto plain = make_gl_renderer({});
  RenderSettings two = s;
  two.method = Method::TwoPass;
  two.n = 3;
  two.analyze_aux = true;
  for (int t = 0; t < kSteps; ++t)
    test::expect_same_frame(streamed[std::size_t(t)],
                            plain->render(steps[std::size_t(t)], cam, two),
                            "sequence step " + std::to_string(t));
#endif
}

// The real 4-D scan (nibabel's fMRI run, scripts/fetch_data.sh): both steps read, differ, and
// play with certified two-pass exact against the full traversal.
TEST(Series, RealFmriRunPlaysExactly) {
  const std::string path = test::data_dir() + "/mri4d/example4d.nii.gz";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not fetched (scripts/fetch_data.sh)";
  const VolumeSeries series = VolumeSeries::open(path);
  ASSERT_EQ(series.steps(), 2);
  EXPECT_EQ(series.header().dims, (Dims{128, 96, 24}));
  EXPECT_DOUBLE_EQ(series.header().time_spacing, 2000);
  const Volume a = series.load(0), b = series.load(1);
  EXPECT_NE(std::memcmp(a.data(), b.data(), a.byte_size()), 0);
  auto renderer = make_cpu_renderer({});
  SequenceSpec spec;
  spec.kind = SequenceKind::Time;
  spec.frames = 2;
  spec.series = &series;
  spec.camera = test::view(20, 10, 96);
  spec.surfaces = {{suggest_isovalues(compute_histogram(a), 1).at(0), {0.9f, 0.8f, 0.7f, 1}}};
  SequenceOptions opts;
  for (const SequenceFrame& f : run_sequence(*renderer, spec, opts)) {
    ASSERT_TRUE(f.stats.comparison);
    EXPECT_EQ(f.stats.comparison->fidelity.wrong_pixels, 0u) << "step " << f.time_step;
    EXPECT_GT(f.stats.hit_pixels, 500u) << "step " << f.time_step;
  }
}

TEST(Series, NanIsovalueIsRefused) {
  const BuiltinVolume b = make_builtin("sphere", 16);
  RenderSettings s;
  s.surfaces = {{std::nan(""), {1, 1, 1, 1}}};
  auto renderer = make_cpu_renderer({});
  const std::string msg = error_of([&] {
    renderer->render(b.volume, make_orbit_camera(b.volume, test::view(0, 0, 8)), s);
  });
  EXPECT_NE(msg.find("isovalue nan is not a finite number"), std::string::npos) << msg;
}

}  // namespace
}  // namespace isocast
