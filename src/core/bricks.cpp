// The k-d split of distributed rendering, the voxels each brick needs, and the bricks' order
// along the rays (isocast/distributed.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "isocast/distributed.h"
#include "isocast/error.h"

namespace isocast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Splits `box` (whose part is `part`) into `count` bricks below node `node`.
void split_node(BrickSplit& split, int node, const VoxelBox& box, const RayPart& part,
                int count) {
  if (count == 1) {
    split.nodes[node].brick = int(split.bricks.size());
    split.bricks.push_back({box, part});
    return;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (box.size[a] > box.size[axis]) axis = a;
  const int low_count = count / 2;
  const std::int64_t extent = box.size[axis];
  if (extent < 2)
    throw InputError("cannot split a volume of " + std::to_string(split.full[0]) + "x" +
                     std::to_string(split.full[1]) + "x" + std::to_string(split.full[2]) +
                     " voxels into " + std::to_string(split.bricks.size() + count) +
                     " bricks or more: a brick would hold no voxel");
  const std::int64_t cut =
      std::clamp<std::int64_t>((extent * low_count + count / 2) / count, 1, extent - 1);
  const std::int64_t plane = box.origin[axis] + cut;
  VoxelBox low = box, high = box;
  low.size[axis] = cut;
  high.origin[axis] = plane;
  high.size[axis] = extent - cut;
  RayPart low_part = part, high_part = part;
  low_part.hi[axis] = double(plane);
  high_part.lo[axis] = double(plane);
  BrickSplit::Node n;
  n.axis = axis;
  n.plane = plane;
  n.low = int(split.nodes.size());
  n.high = n.low + 1;
  split.nodes[node] = n;
  split.nodes.resize(split.nodes.size() + 2);
  split_node(split, n.low, low, low_part, low_count);
  split_node(split, n.high, high, high_part, count - low_count);
}

void order_node(const BrickSplit& split, int node, const Vec3& eye, const Vec3& forward,
                bool orthographic, std::vector<int>& order) {
  const BrickSplit::Node& n = split.nodes[node];
  if (n.axis < 0) {
    order.push_back(n.brick);
    return;
  }
  // Rays start at the eye (perspective) and leave the eye's side of the plane for good; an
  // orthographic view crosses every plane the way it looks. The eye as the rays have it:
  // rounded to float.
  const bool low_first = orthographic ? forward[n.axis] >= 0
                                      : double(float(eye[n.axis])) < double(n.plane);
  order_node(split, low_first ? n.low : n.high, eye, forward, orthographic, order);
  order_node(split, low_first ? n.high : n.low, eye, forward, orthographic, order);
}

}  // namespace

BrickSplit split_bricks(const Dims& full, int count) {
  if (count < 1 || count > 4096)
    throw InputError("the brick count must be within 1..4096, got " + std::to_string(count));
  BrickSplit split;
  split.full = full;
  split.nodes.resize(1);
  split_node(split, 0, {{0, 0, 0}, full}, {{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}}, count);
  return split;
}

Vec3 lattice_margin(const Volume& volume, double step) {
  const Mat3 w2i = inverse(volume.index_to_world());
  Vec3 m;
  for (int a = 0; a < 3; ++a)
    m[a] = step * length(Vec3{w2i.m[3 * a], w2i.m[3 * a + 1], w2i.m[3 * a + 2]});
  return m;
}

VoxelBox part_voxels(const Volume& volume, const RayPart& part, double step) {
  const Dims full = volume.full_dims();
  const Vec3 m = lattice_margin(volume, step);
  VoxelBox box;
  for (int a = 0; a < 3; ++a) {
    // Samples of the part lie within a sample's move of its box; the gradient reads a voxel
    // either side of a hit and the trilinear lerp one more: 3 below, 4 above, with a voxel of
    // slack for rounding.
    const double lo = std::isfinite(part.lo[a]) ? std::floor(part.lo[a] - m[a]) - 3 : 0;
    const double hi = std::isfinite(part.hi[a]) ? std::floor(part.hi[a] + m[a]) + 4
                                                : double(full[a] - 1);
    const std::int64_t first = std::int64_t(std::clamp(lo, 0.0, double(full[a] - 1)));
    const std::int64_t last = std::int64_t(std::clamp(hi, double(first), double(full[a] - 1)));
    box.origin[a] = first;
    box.size[a] = last - first + 1;
  }
  return box;
}

std::vector<int> visibility_order(const BrickSplit& split, const Volume& volume,
                                  const Camera& camera) {
  const Mat3 w2i = inverse(volume.index_to_world());
  const Vec3 eye = w2i * (camera.eye - volume.geometry().origin);
  const Vec3 forward = w2i * camera.forward;
  std::vector<int> order;
  order_node(split, 0, eye, forward, camera.orthographic, order);
  return order;
}

}  // namespace isocast
