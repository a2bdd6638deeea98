// NIfTI's voxel-to-world transform as a Geometry, for the two readers that parse the header
// differently: the native one through niftilib (nifti_reader.cpp) and the web build's through
// nifti-reader-js (bindings/web/nifti_volume.cpp).
#pragma once

#include "isocast/volume.h"

namespace isocast::detail {

// `rows`: the transform's top 3 rows (sform, qform, or pixdim's scaling): each index axis's
// column gives its spacing (length) and direction, the 4th column the origin.
Geometry nifti_geometry(const double (*rows)[4]);

}  // namespace isocast::detail
