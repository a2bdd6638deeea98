#include "nifti_volume.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "io/file_util.h"
#include "io/nifti_geometry.h"
#include "isocast/error.h"

namespace isocast::web {

namespace {

std::optional<ScalarType> scalar_type(int datatype) {
  switch (datatype) {  // NIfTI's DT_* codes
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

template <class T, class U>
void rescale(const T* in, U* out, std::size_t n, double slope, double inter) {
  for (std::size_t i = 0; i < n; ++i) out[i] = U(double(in[i]) * slope + inter);
}

}  // namespace

NiftiHeader parse_nifti_header(const std::string& json) {
  const auto j = nlohmann::json::parse(json);
  NiftiHeader h;
  h.name = j.at("name").get<std::string>();
  for (int a = 0; a < 3; ++a) {
    h.dims[a] = j.at("dims").at(a).get<std::int64_t>();
    if (h.dims[a] < 1)
      throw_file_error(h.name, "dim[" + std::to_string(a + 1) + "] = " +
                                   std::to_string(h.dims[a]) + "; a volume needs 1 or more");
  }
  const int datatype = j.at("datatype").get<int>();
  const std::optional<ScalarType> stored = scalar_type(datatype);
  if (!stored)
    throw_file_error(h.name, "unsupported scalar type (NIfTI datatype " +
                                 std::to_string(datatype) + ")");
  h.stored = *stored;
  h.little_endian = j.at("little_endian").get<bool>();
  h.slope = j.at("slope").get<double>();
  h.inter = j.at("inter").get<double>();
  if (j.at("affine").is_null()) {
    for (int a = 0; a < 3; ++a) {
      const double d = j.at("pixdim").at(a).get<double>();
      h.affine[a][a] = std::isfinite(d) && d > 0 ? d : 1.0;
    }
  } else {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) h.affine[r][c] = j.at("affine").at(r).at(c).get<double>();
  }
  return h;
}

Volume decode_nifti(Volume stored, const NiftiHeader& h) {
  if (detail::host_is_big_endian() == h.little_endian)
    detail::swap_bytes(stored.data(), stored.voxel_count(), scalar_size(stored.type()));
  const bool scaled = std::isfinite(h.slope) && std::isfinite(h.inter) && h.slope != 0 &&
                      (h.slope != 1 || h.inter != 0);
  Volume v = stored;
  if (scaled) {
    const ScalarType type =
        stored.type() == ScalarType::Float64 ? ScalarType::Float64 : ScalarType::Float32;
    v = Volume::allocate(stored.dims(), type, h.name);
    visit_scalar(stored, [&](const auto* in) {
      if (type == ScalarType::Float64)
        rescale(in, v.as<double>(), v.voxel_count(), h.slope, h.inter);
      else
        rescale(in, v.as<float>(), v.voxel_count(), h.slope, h.inter);
    });
  }
  const Geometry g = detail::nifti_geometry(h.affine);
  if (!std::isfinite(g.origin.x + g.origin.y + g.origin.z))
    throw_file_error(h.name, "the transform's offset (origin) is not finite");
  v.set_geometry(g);
  v.source = h.name;
  return v;
}

}  // namespace isocast::web
