// The min-max pyramid of a volume, for empty-space skipping (algorithm.md §6, docs/design.md):
// per cell of S^3 voxel cells the range of its (S+1)^3 voxels, so that neighbouring cells share
// their face voxels, and coarser levels as the ranges of their children. It depends on the
// voxels only, not on the isovalues: a frame classifies cells against its own. Both backends
// read it in the packed form of shaders/contract.h (ISOCAST_RANGE_*).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "isocast/image_memory.h"
#include "isocast/render.h"
#include "isocast/volume.h"
#include "shaders/contract.h"

namespace isocast {

// Written in full as a pyramid is built, as a frame's images are: in their memory (fresh pages
// are huge ones, and a series' next step takes the last step's block).
using PyramidWords = std::vector<std::uint32_t, ImageAllocator<std::uint32_t>>;

struct MinMaxPyramid {
  std::vector<int> cells;                 // cell side per level, in voxel cells, finest first
  std::vector<std::array<int, 3>> grid;   // cells per axis per level
  std::vector<std::uint32_t> offsets;     // the first word of each level
  int format = ISOCAST_RANGE_F32;         // ISOCAST_RANGE_*
  int words_per_cell = 2;
  PyramidWords words;
  double build_ms = 0;  // how long building it took

  std::size_t bytes() const { return words.size() * sizeof(std::uint32_t); }
};

// Checks a pyramid's cell sides: 1 to ISOCAST_MAX_LEVELS levels, powers of two up to
// ISOCAST_MAX_CELL, each a multiple of the one before (InputError otherwise).
void check_pyramid_cells(const std::vector<int>& cells);

// Builds the pyramid on `threads` threads (0: all).
MinMaxPyramid build_minmax_pyramid(const Volume& volume, const std::vector<int>& cells,
                                   int threads);

// The volume's pyramid with these cell sides, from its VolumeCache: built on the first call
// (`built`, when given, says whether this call built it), kept while the volume lives.
std::shared_ptr<const MinMaxPyramid> cached_minmax_pyramid(const Volume& volume,
                                                          const std::vector<int>& cells,
                                                          int threads, bool* built = nullptr);

// The frame's skipping fields (FrameParams::skip, skip_grid, skip_offset) for this pyramid;
// `settings` say whether the marches skip with it (else it serves certification only) and
// whether the walks look down to voxel cells.
void set_skip_params(shader::FrameParams& params, const MinMaxPyramid& pyramid,
                     const RenderSettings& settings);

}  // namespace isocast
