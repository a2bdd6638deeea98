// NIfTI's stored voxels as the values the file means, shared by the two readers that parse the
// header differently: the native one through niftilib (nifti_reader.cpp) and the web build's
// through nifti-reader-js (bindings/web/nifti_volume.cpp), so that both read a file alike.
#pragma once

#include <optional>

#include "isocast/volume.h"

namespace isocast::detail {

// The scalar type of a NIfTI datatype code (DT_UINT8 = 2, ... DT_FLOAT64 = 64), or none for
// the codes isocast does not read (complex, RGB, 64-bit integers, ...).
std::optional<ScalarType> nifti_scalar_type(int datatype);

// scl_slope and scl_inter as NIfTI-1 reads them: a slope of 0 (or a non-finite one) means
// "not scaled", as does slope 1 with intercept 0.
struct NiftiScaling {
  double slope = 0, inter = 0;
  bool applies() const;
  // The type of the values: float32 for scaled integers and float32, float64 stays float64.
  ScalarType value_type(ScalarType stored) const;
};

// The values of `stored`: NaN and infinite floats become 0 first (as niftilib's
// nifti_image_load makes them, IS_GOOD_FLOAT), then value * slope + inter. The result keeps
// `stored`'s window (a box of a larger volume); its geometry is the caller's to set.
Volume nifti_values(Volume stored, const NiftiScaling& scaling, const std::string& source);

}  // namespace isocast::detail
