#include "nifti_volume.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "io/file_util.h"
#include "io/nifti_geometry.h"
#include "io/nifti_values.h"
#include "io/voxel_data.h"
#include "isocast/error.h"

namespace isocast::web {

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
  const std::optional<ScalarType> stored = detail::nifti_scalar_type(datatype);
  if (!stored)
    throw_file_error(h.name, "unsupported scalar type (NIfTI datatype " +
                                 std::to_string(datatype) + ")");
  h.stored = *stored;
  h.time_steps = j.at("time_steps").get<std::int64_t>();
  const std::uint64_t step_bytes = Volume::checked_byte_size(h.dims, h.stored, h.name);
  const std::uint64_t needed = detail::series_bytes(h.name, step_bytes, h.time_steps);
  const std::uint64_t found = j.at("voxel_bytes").get<std::uint64_t>();
  if (found < needed)
    throw_file_error(h.name, "truncated: expected " + std::to_string(needed) +
                                 " bytes of voxel data" +
                                 (h.time_steps > 1 ? " (" + std::to_string(h.time_steps) +
                                                         " time steps of " +
                                                         std::to_string(step_bytes) + ")"
                                                   : std::string()) +
                                 ", found " + std::to_string(found));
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
  Volume v = detail::nifti_values(stored, {h.slope, h.inter}, h.name);
  const Geometry g = detail::nifti_geometry(h.affine);
  if (!std::isfinite(g.origin.x + g.origin.y + g.origin.z))
    throw_file_error(h.name, "the transform's offset (origin) is not finite");
  v.set_geometry(g);
  v.source = h.name;
  return v;
}

}  // namespace isocast::web
