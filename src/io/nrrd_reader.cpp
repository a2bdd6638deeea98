// NRRD volume reader: single-channel 3-D volumes, attached or detached, raw or gzip.
#include <cmath>

#include "io/nrrd_header.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

Volume read_nrrd(const std::string& path, const LoadOptions& options) {
  const detail::NrrdHeader h = detail::read_nrrd_header(path);
  if (h.dimension != 3)
    throw_file_error(path, "is not 3-D (dimension: " + std::to_string(h.dimension) +
                               "); only single-channel 3-D volumes can be loaded");
  Geometry g;
  if (!h.directions.empty()) {
    // Space directions are the index axes in world space, scaled by the spacing.
    Vec3 columns[3];
    for (int a = 0; a < 3; ++a) {
      if (!h.directions[a])
        throw_file_error(path, "'space directions' gives axis " + std::to_string(a) +
                                   " as 'none'; all three axes must be spatial");
      g.spacing[a] = length(*h.directions[a]);
      if (!(g.spacing[a] > 0))
        throw_file_error(path,
                         "'space directions' gives axis " + std::to_string(a) + " zero length");
      columns[a] = *h.directions[a] / g.spacing[a];
    }
    g.direction = Mat3::from_columns(columns[0], columns[1], columns[2]);
  } else if (!h.spacings.empty()) {
    // No orientation: axes along RAS; a negative spacing flips its axis, "nan" means unknown.
    for (int a = 0; a < 3; ++a) {
      const double s = h.spacings[a];
      const bool known = std::isfinite(s) && s != 0;
      g.spacing[a] = known ? std::abs(s) : 1.0;
      g.direction(a, a) = known && s < 0 ? -1.0 : 1.0;
    }
  }
  if (h.origin) g.origin = *h.origin;
  Volume v =
      detail::load_voxels(path, {h.sizes[0], h.sizes[1], h.sizes[2]}, h.type, h.layout, options);
  v.set_geometry(g);
  return v;
}

}  // namespace isocast
