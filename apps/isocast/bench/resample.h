// A volume resampled to N^3 voxels over the same voxel-centre box, for the scaling study: the
// same anatomy at 128^3 .. 512^3 and beyond, from one real scan.
#pragma once

#include "isocast/volume.h"

namespace isocast::bench {

// Trilinear, in the stored type (rounded for integer types). The geometry keeps the origin and
// direction; the spacing becomes extent / (N - 1) along each axis. `threads` 0: all.
Volume resample_cube(const Volume& volume, int n, int threads = 0);

}  // namespace isocast::bench
