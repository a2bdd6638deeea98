// Certified two-pass (algorithm.md §6, docs/design.md): every pixel starts only where the
// min-max pyramid proves its cell's rays empty, so the image is the plain ray caster's bit for
// bit (colour, depth, layer) at every n and with the adaptive n, on the volumes that break a
// lossy method (builtin:ribs: rods and plates 0.5..2 voxels thick in front of a body), every
// built-in, the real scans and the sequences. The paper's uncertified method does lose pixels
// there, which shows the certificate is what makes the difference; and the fidelity headline
// counts a pixel that hits too deep, which a hit/miss count does not. GL variants are in
// gl_parity_test.cpp.
#include <gtest/gtest.h>

#include <fstream>

#include "certify_checks.h"
#include "isocast/adaptive.h"
#include "isocast/builtin.h"
#include "isocast/fidelity.h"
#include "isocast/io.h"
#include "isocast/sequence.h"
#include "test_support.h"

namespace isocast {
namespace {

using test::view;

class CertifyEveryBuiltin : public testing::TestWithParam<std::string> {};

TEST_P(CertifyEveryBuiltin, EqualsThePlainBaselineAtEveryN) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin(GetParam(), 61);  // 61 - 1: not a multiple of 8 or 32
  // Oblique, along an axis (grazing the axis-aligned faces), and along the cube's diagonal. From
  // n = 7 on, pass 2 splits each cell into parts with beams of their own (4 + 3 pixels at 7, 7 +
  // 6 at 13), and the images' sides are multiples of neither.
  for (const CameraParams& p : {view(30, 20, 97), view(0, 0, 80, true), view(45, 35.26439, 73)})
    for (int n = 2; n <= 13; ++n)
      test::expect_certified_exact(*cpu, b.volume, b.surfaces, n, p);
}

INSTANTIATE_TEST_SUITE_P(Builtins, CertifyEveryBuiltin, testing::ValuesIn(builtin_names()));

TEST(Certify, TheRealScansEqualThePlainBaseline) {
  auto cpu = make_cpu_renderer();
  const int found = test::for_each_sample_scan([&](const Volume& v, const test::SampleScan& s) {
    for (const CameraParams& p : {view(35, 20, 160), view(180, 0, 128, true)})
      for (int n : {2, 3, 5, 7, 8, 10, 13}) test::expect_certified_exact(*cpu, v, s.surfaces, n, p);
  });
  if (!found)
    GTEST_SKIP() << "no sample scans in " << test::data_dir() << " (scripts/fetch_data.sh)";
}

TEST(Certify, TheAdaptiveNEqualsThePlainBaseline) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("ribs", 96);
  AdaptiveRenderer adaptive(*cpu);
  RenderSettings s = test::certified(b.surfaces, RenderSettings{}.n);
  const Camera cam = make_orbit_camera(b.volume, view(20, 10, 160));
  const Frame f = adaptive.settle(b.volume, cam, s, 8);
  RenderSettings plain = s;
  plain.method = Method::Baseline;
  plain.skip = SkipMode::None;
  test::expect_same_image(f, cpu->render(b.volume, cam, plain), "ribs auto n");
}

// Every frame of an orbit, a zoom and an isovalue sweep, with the adaptive n, against the plain
// baseline of the same frame.
TEST(Certify, EveryFrameOfTheSequencesIsExact) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("ribs", 72);
  for (SequenceKind kind : {SequenceKind::Orbit, SequenceKind::Zoom, SequenceKind::IsoSweep}) {
    SequenceSpec spec;
    spec.kind = kind;
    spec.frames = 8;
    spec.camera = view(10, 15, 128);
    spec.surfaces = b.surfaces;
    spec.iso_from = -0.6;
    spec.iso_to = 0.6;
    spec.volume = &b.volume;
    SequenceOptions o;
    o.n = 0;  // the adaptive controller
    o.settings = test::certified(b.surfaces, 4);
    for (const SequenceFrame& f : run_sequence(*cpu, spec, o)) {
      ASSERT_TRUE(f.stats.comparison.has_value());
      const Fidelity& fid = f.stats.comparison->fidelity;
      EXPECT_TRUE(fid.identical()) << sequence_kind_name(kind) << " frame " << f.index << ": "
                                   << fid.wrong_pixels << " wrong, max colour error "
                                   << fid.max_color_error << ", depth "
                                   << fid.max_depth_error_steps << " steps";
      EXPECT_EQ(fid.wrong_pixels, 0u);
    }
  }
}

// The paper's method (certify off) does lose thin structures on ribs: so the certificate, not
// the volume, is what keeps certified two-pass exact.
TEST(Certify, WithoutTheCertificateRibsLosePixels) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("ribs", 128);
  const Camera cam = make_orbit_camera(b.volume, view(0, 0, 256));
  RenderSettings plain = test::certified(b.surfaces, 1);
  plain.method = Method::Baseline;
  plain.skip = SkipMode::None;
  const Frame reference = cpu->render(b.volume, cam, plain);
  const double step = reference.stats.step;
  for (int n : {6, 10}) {
    RenderSettings s = test::certified(b.surfaces, n);
    s.certify = false;
    const Fidelity lossy = compare_frames(cpu->render(b.volume, cam, s), reference, step);
    EXPECT_GT(lossy.wrong_pixels, 0u) << "n=" << n << ": the paper's method lost nothing";
    s.certify = true;
    const Frame certified = cpu->render(b.volume, cam, s);
    EXPECT_EQ(compare_frames(certified, reference, step).wrong_pixels, 0u) << "n=" << n;
    EXPECT_GT(certified.stats.certified_pixels, 0u) << "n=" << n;
  }
}

// A pixel that hits the same layer far too deep (a thin rib skipped, the body behind it found)
// is a wrong pixel; hit/miss does not see it.
TEST(Fidelity, WrongPixelsCountAPixelThatHitsTooDeep) {
  Frame reference, test;
  for (Frame* f : {&reference, &test}) {
    f->color = Image<Rgba8>(4, 1, Rgba8{0, 0, 0, 255});
    f->depth = Image<float>(4, 1, 10.0f);
    f->layer = Image<std::int8_t>(4, 1, std::int8_t(0));
  }
  test.depth.at(1, 0) = 10.0f + 5 * 0.5f;  // five steps of 0.5 deeper, same colour and layer
  test.depth.at(2, 0) = 10.0f + 0.4f;      // within a step: not wrong
  const Fidelity f = compare_frames(test, reference, 0.5);
  EXPECT_EQ(f.hit_miss_mismatch, 0u);
  EXPECT_EQ(f.layer_mismatch, 0u);
  EXPECT_EQ(f.depth_mismatch, 1u);
  EXPECT_EQ(f.wrong_pixels, 1u);
  EXPECT_DOUBLE_EQ(f.wrong_share, 0.25);
}

}  // namespace
}  // namespace isocast
