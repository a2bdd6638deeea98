#include "io/nifti_values.h"

#include <cmath>

namespace isocast::detail {

namespace {

template <class T, class U>
void rescale(const T* in, U* out, std::size_t n, double slope, double inter) {
  for (std::size_t i = 0; i < n; ++i) out[i] = U(double(in[i]) * slope + inter);
}

template <class T>
void zero_non_finite(T* values, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(values[i])) values[i] = 0;
}

}  // namespace

std::optional<ScalarType> nifti_scalar_type(int datatype) {
  switch (datatype) {  // NIfTI's DT_* codes (nifti1.h)
    case 2:
      return ScalarType::UInt8;
    case 256:
      return ScalarType::Int8;
    case 512:
      return ScalarType::UInt16;
    case 4:
      return ScalarType::Int16;
    case 768:
      return ScalarType::UInt32;
    case 8:
      return ScalarType::Int32;
    case 16:
      return ScalarType::Float32;
    case 64:
      return ScalarType::Float64;
    default:
      return std::nullopt;
  }
}

bool NiftiScaling::applies() const {
  return std::isfinite(slope) && std::isfinite(inter) && slope != 0 && (slope != 1 || inter != 0);
}

ScalarType NiftiScaling::value_type(ScalarType stored) const {
  return applies() && stored != ScalarType::Float64 ? ScalarType::Float32 : stored;
}

Volume nifti_values(Volume stored, const NiftiScaling& scaling, const std::string& source) {
  if (stored.type() == ScalarType::Float32) zero_non_finite(stored.as<float>(), stored.voxel_count());
  if (stored.type() == ScalarType::Float64)
    zero_non_finite(stored.as<double>(), stored.voxel_count());
  if (!scaling.applies()) return stored;
  const ScalarType type = scaling.value_type(stored.type());
  Volume out = type == stored.type() ? stored : Volume::allocate(stored.dims(), type, source);
  visit_scalar(stored, [&](const auto* in) {
    if (type == ScalarType::Float64)
      rescale(in, out.as<double>(), stored.voxel_count(), scaling.slope, scaling.inter);
    else
      rescale(in, out.as<float>(), stored.voxel_count(), scaling.slope, scaling.inter);
  });
  out.set_window(stored.window(), stored.full_dims());
  return out;
}

}  // namespace isocast::detail
