// Sort-last distributed rendering (docs/design.md, "Distributed rendering"): the volume is split
// into bricks by a k-d split, each process draws its brick's part of every ray
// (RenderSettings::part) from the brick's voxels and their ghost voxels, and the parts are
// composited front to back in the bricks' visibility order. Opaque surfaces come out as one
// process draws them, bit for bit; transparent ones within rounding (the sums are regrouped).
// `isocast render --distributed` runs it over MPI (apps/isocast/distributed/); this header is
// the part that needs no MPI.
#pragma once

#include <cstdint>
#include <vector>

#include "isocast/camera.h"
#include "isocast/image.h"
#include "isocast/render.h"
#include "isocast/volume.h"

namespace isocast {

// One brick: the voxels it owns and its part of the rays (RayPart: the owned voxels' box with
// an infinite bound at the volume's faces, so the parts of a split cover all of space).
struct Brick {
  VoxelBox owned;
  RayPart part;
};

// A k-d split of a grid into bricks. Each node cuts its box across its longest axis at a voxel
// plane, its sides getting voxels in proportion to the bricks they hold, so bricks are boxes
// whose order along any ray follows from the tree (visibility_order).
struct BrickSplit {
  Dims full{0, 0, 0};
  std::vector<Brick> bricks;
  struct Node {
    int axis = -1;            // -1: a leaf, holding `brick`
    std::int64_t plane = 0;   // the low side owns p < plane along `axis`
    int low = -1, high = -1;  // child nodes
    int brick = -1;
  };
  std::vector<Node> nodes;  // nodes[0] is the root
};

// Splits a grid of `full` voxels into `count` bricks (InputError when count is outside 1..4096
// or the grid has too few voxels along the axes to cut).
BrickSplit split_bricks(const Dims& full, int count);

// How far, at most, a ray's position moves along each index axis from one sample to the next
// (step `step` mm through `volume`'s geometry: step times the norm of the world-to-index
// matrix's row).
Vec3 lattice_margin(const Volume& volume, double step);

// The voxels a brick must hold to draw `part` of rays of step `step` mm: the part's box, grown
// by a sample's move (the first sample before the part), the gradient's voxel and the
// trilinear neighbour, clipped to the grid of volume.full_dims() (the exact walk's needs are
// inside: the cell before the part's first, the gradient's voxel 1 beyond either end). Only the
// volume's geometry and full_dims count, so a header read (a one-voxel brick) is enough.
VoxelBox part_voxels(const Volume& volume, const RayPart& part, double step);

// The bricks front to back for this camera: the order in which every ray of the frame meets
// them (at each node, the side of the plane the eye is on first; orthographic: the side the
// view comes from).
std::vector<int> visibility_order(const BrickSplit& split, const Volume& volume,
                                  const Camera& camera);

// A pixel of one part, as processes send it: the premultiplied colour, the first hit's depth
// (kMissDepth on a miss) and surface (kMissLayer).
struct PartPixel {
  Rgba premultiplied{0, 0, 0, 0};
  float depth = kMissDepth;
  std::int32_t layer = kMissLayer;
};
static_assert(sizeof(PartPixel) == 24);

// A part's frame (rendered with RenderSettings::part) as its pixels.
std::vector<PartPixel> part_pixels(const Frame& frame);

// Composites `count` pixels of several parts, given front to back (parts[p][i] is pixel i of
// the p-th part in visibility order), over `background` as one process's frame would finish
// them: colour, first-hit depth and surface. A part behind an opaque sum (alpha 0.99, the
// rays' own termination) is left out.
void composite_parts(const std::vector<const PartPixel*>& parts, std::size_t count,
                     const Rgba& background, Rgba8* color, float* depth, std::int8_t* layer);

}  // namespace isocast
