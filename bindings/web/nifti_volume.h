// NIfTI in the page: nifti-reader-js (npm) parses the header and inflates .nii.gz, since
// niftilib, which the native reader uses, is not available as source here; the worker hands the
// fields and the voxels over, and this decodes them as src/io/nifti_reader.cpp does: sform when
// set, else qform, else pixdim; the values through io/nifti_values.h (NaN and infinities as 0,
// value * slope + inter into float32, float64 staying float64).
#pragma once

#include <cstdint>
#include <string>

#include "isocast/volume.h"

namespace isocast::web {

struct NiftiHeader {
  std::string name;  // the file, for messages and Volume::source
  Dims dims{0, 0, 0};  // one time step's
  std::int64_t time_steps = 1;
  ScalarType stored = ScalarType::UInt8;
  bool little_endian = true;
  double slope = 0, inter = 0;
  // The voxel-to-world transform's top 3 rows (sform or qform), or pixdim's scaling.
  double affine[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
};

// The worker's JSON: {"name", "dims": [x, y, z], "time_steps", "voxel_bytes" (what the file
// holds from vox_offset on), "datatype": NIfTI code, "little_endian", "slope", "inter",
// "affine": 3 rows of 4, or null with "pixdim": [dx, dy, dz]}. InputError naming the file for
// an unsupported type, bad dims, or voxels short of every step's (a truncated last step is
// refused whichever step is read, as the native reader does).
NiftiHeader parse_nifti_header(const std::string& json);

// The stored voxels (filled by the worker) as the volume the file means.
Volume decode_nifti(Volume stored, const NiftiHeader& h);

}  // namespace isocast::web
