// Distributed rendering without MPI (isocast/distributed.h): the k-d split, and frames drawn
// brick by brick, each from its own brick's voxels, composited in visibility order, against
// the frame one process draws of the whole volume, with either intersection (exact: each brick
// walks the voxel cells of its part; sampled: the lattice samples of its part). Opaque surfaces
// must match bit for bit, transparent ones within 1/255 per channel. The MPI transport is
// tested in cli_distributed_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "frame_checks.h"
#include "isocast/builtin.h"
#include "isocast/distributed.h"
#include "isocast/error.h"
#include "test_support.h"

namespace isocast {
namespace {

// The frame of `count` bricks of a built-in, each made on its own (make_builtin's region).
Frame render_bricks(const std::string& name, int size, const Camera& camera,
                    RenderSettings settings, int count) {
  const BrickSplit split = split_bricks({size, size, size}, count);
  // Any brick serves as the header: geometry and full_dims are the whole volume's.
  const Volume header = make_builtin(name, size, 0, VoxelBox{{0, 0, 0}, {1, 1, 1}}).volume;
  const double h = resolve_step(header, settings);
  const std::vector<int> order = visibility_order(split, header, camera);
  std::vector<std::vector<PartPixel>> parts(count);
  auto renderer = make_cpu_renderer();
  for (int b = 0; b < count; ++b) {
    settings.part = split.bricks[b].part;
    const VoxelBox box = part_voxels(header, *settings.part, h);
    const Volume brick = make_builtin(name, size, 0, box).volume;
    parts[b] = part_pixels(renderer->render(brick, camera, settings));
  }
  std::vector<const PartPixel*> in_order;
  for (int b : order) in_order.push_back(parts[b].data());
  Frame f;
  f.color = Image<Rgba8>(camera.width, camera.height);
  f.depth = Image<float>(camera.width, camera.height);
  f.layer = Image<std::int8_t>(camera.width, camera.height);
  composite_parts(in_order, f.color.pixels.size(), settings.background, f.color.pixels.data(),
                  f.depth.pixels.data(), f.layer.pixels.data());
  return f;
}

TEST(BrickSplit, PartitionsTheGridIntoBoxes) {
  for (const Dims full : {Dims{13, 7, 5}, Dims{64, 64, 64}, Dims{256, 256, 113}})
    for (int count = 1; count <= 9; ++count) {
      const BrickSplit split = split_bricks(full, count);
      ASSERT_EQ(int(split.bricks.size()), count);
      std::int64_t voxels = 0;
      for (const Brick& b : split.bricks) {
        check_voxel_box(b.owned, full, "brick");
        voxels += b.owned.size[0] * b.owned.size[1] * b.owned.size[2];
        for (int a = 0; a < 3; ++a) {
          // Inner faces are voxel planes; outer ones reach to infinity.
          EXPECT_EQ(b.part.lo[a], b.owned.origin[a] == 0 ? -INFINITY : double(b.owned.origin[a]));
          const std::int64_t end = b.owned.origin[a] + b.owned.size[a];
          EXPECT_EQ(b.part.hi[a], end == full[a] ? INFINITY : double(end));
        }
      }
      EXPECT_EQ(voxels, full[0] * full[1] * full[2]) << count;
    }
  // The longest axis is cut first.
  const BrickSplit two = split_bricks({10, 40, 20}, 2);
  EXPECT_EQ(two.nodes[0].axis, 1);
  EXPECT_EQ(two.nodes[0].plane, 20);
  EXPECT_THROW(split_bricks({2, 1, 1}, 3), InputError);
  EXPECT_THROW(split_bricks({64, 64, 64}, 0), InputError);
}

TEST(BrickSplit, VisibilityOrderPutsTheEyesSideFirst) {
  const BrickSplit split = split_bricks({64, 64, 64}, 2);  // cut along x at 32
  const Volume v = make_builtin("sphere", 64).volume;
  Camera c = make_orbit_camera(v, test::view(90, 0, 16));  // the patient's left: -x
  EXPECT_EQ(visibility_order(split, v, c), (std::vector<int>{0, 1}));
  c = make_orbit_camera(v, test::view(270, 0, 16));
  EXPECT_EQ(visibility_order(split, v, c), (std::vector<int>{1, 0}));
  c = make_orbit_camera(v, test::view(270, 0, 16, true));
  EXPECT_EQ(visibility_order(split, v, c), (std::vector<int>{1, 0}));
}

TEST(PartVoxels, CoverTheSamplesGhostsAndClipToTheGrid) {
  const Volume v = make_builtin("sphere", 40).volume;
  const BrickSplit split = split_bricks({40, 40, 40}, 2);
  const VoxelBox low = part_voxels(v, split.bricks[0].part, 0.5);
  EXPECT_EQ(low.origin, (Dims{0, 0, 0}));
  EXPECT_EQ(low.size, (Dims{20 + 4 + 1, 40, 40}));  // the plane at 20, half a voxel's step
  const VoxelBox high = part_voxels(v, split.bricks[1].part, 0.5);
  EXPECT_EQ(high.origin, (Dims{20 - 1 - 3, 0, 0}));
  EXPECT_EQ(high.origin[0] + high.size[0], 40);
  // The exact walk reads, beyond its part's cells (voxels 20..39 of the high brick, 0..20 of
  // the low one), the cell before the first (one voxel more) and the gradient's (one more on
  // either side): whatever the step, even the shortest.
  for (const double step : {1.0 / 64, 0.5, 2.0}) {  // 1/64 voxel: the shortest allowed
    EXPECT_LE(part_voxels(v, split.bricks[1].part, step).origin[0], 20 - 1) << step;
    const VoxelBox l = part_voxels(v, split.bricks[0].part, step);
    EXPECT_GE(l.origin[0] + l.size[0] - 1, 20 + 1) << step;
  }
}

// A brick cannot draw without its part, nor a part its voxels do not hold.
TEST(DistributedRender, RefusesABrickWithoutItsVoxels) {
  auto renderer = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("sphere", 40, 0, VoxelBox{{0, 0, 0}, {20, 40, 40}});
  for (const Intersect intersect : {Intersect::Exact, Intersect::Sampled}) {
    RenderSettings s;
    s.intersect = intersect;
    s.surfaces = b.surfaces;
    const Camera c = make_orbit_camera(b.volume, test::view(0, 0, 16));
    EXPECT_THROW(renderer->render(b.volume, c, s), InputError);
    s.part = split_bricks({40, 40, 40}, 2).bricks[0].part;  // needs voxels up to 24
    EXPECT_THROW(renderer->render(b.volume, c, s), InputError);
  }
}

struct Case {
  std::string name;
  int size;
};

// Every built-in (shells is transparent), sizes that no cell side divides, 1..5 bricks (the
// sampled lattice: 1, 2, 3, 5), both intersections, the skipping baseline, the plain one and
// certified two-pass with and without skipping, views along and across the cuts, a grazing
// one and an orthographic one.
TEST(DistributedRender, BricksCompositeToTheSingleProcessFrame) {
  auto renderer = make_cpu_renderer();
  const std::vector<CameraParams> views = {test::view(0, 0, 48), test::view(90, 0, 48),
                                           test::view(33, 41, 48), test::view(90, 0.5, 48),
                                           test::view(200, -20, 48, true)};
  for (const Case& k : std::vector<Case>{{"sphere", 37}, {"torus", 45}, {"filaments", 45},
                                         {"ribs", 50}, {"blobs", 41}, {"noise", 39},
                                         {"shells", 43}}) {
    const BuiltinVolume whole = make_builtin(k.name, k.size);
    const bool transparent = k.name == "shells";
    for (std::size_t v = 0; v < views.size(); ++v) {
      const Camera camera = make_orbit_camera(whole.volume, views[v]);
      for (int mode = 0; mode < 8; ++mode) {
        RenderSettings s;
        s.intersect = mode < 4 ? Intersect::Exact : Intersect::Sampled;
        s.surfaces = whole.surfaces;
        s.method = mode % 4 < 2 ? Method::Baseline : Method::TwoPass;
        s.n = 3 + int(v);
        if (mode % 2 == 1) s.skip = SkipMode::None;
        const Frame ref = renderer->render(whole.volume, camera, s);
        ASSERT_GT(ref.stats.hit_pixels, 0u) << k.name << " view " << v;
        const std::vector<int> counts =
            s.intersect == Intersect::Exact ? std::vector<int>{1, 2, 3, 4, 5}
                                            : std::vector<int>{1, 2, 3, 5};
        for (int count : counts) {
          const Frame f = render_bricks(k.name, k.size, camera, s, count);
          const std::string what = k.name + " view " + std::to_string(v) + " " +
                                   intersect_name(s.intersect) + " " + method_name(s.method) +
                                   (s.skip == SkipMode::None ? " no skipping" : "") + " bricks " +
                                   std::to_string(count);
          if (transparent) {
            EXPECT_LE(test::max_channel_difference(f.color, ref.color), 1) << what;
            EXPECT_EQ(f.depth.pixels, ref.depth.pixels) << what;
            EXPECT_EQ(f.layer.pixels, ref.layer.pixels) << what;
          } else {
            test::expect_same_image(f, ref, what);
          }
        }
      }
    }
  }
}

// The eye inside the volume, close to a cut: rays leave the eye's brick in every direction.
TEST(DistributedRender, EyeInsideTheVolume) {
  auto renderer = make_cpu_renderer();
  const BuiltinVolume whole = make_builtin("ribs", 48);
  Camera camera = make_orbit_camera(whole.volume, test::view(90, 10, 40));
  camera.eye = Vec3{0.3, 2.0, -1.0};  // world; the cut along x sits at the centre
  camera.half_height = 1.2;
  for (const Intersect intersect : {Intersect::Exact, Intersect::Sampled})
    for (const Method method : {Method::TwoPass, Method::Baseline}) {
      RenderSettings s;
      s.intersect = intersect;
      s.method = method;
      s.surfaces = whole.surfaces;
      const Frame ref = renderer->render(whole.volume, camera, s);
      ASSERT_GT(ref.stats.hit_pixels, 400u);  // the ribs around the eye fill much of the view
      for (int count : {2, 3, 4, 5})
        test::expect_same_image(render_bricks("ribs", 48, camera, s, count), ref,
                                std::string(intersect_name(intersect)) + " " +
                                    method_name(method) + " bricks " + std::to_string(count));
    }
}

}  // namespace
}  // namespace isocast
