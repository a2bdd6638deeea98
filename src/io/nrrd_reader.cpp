// NRRD volume reader: single-channel 3-D volumes and 4-D time series (a time or list axis after
// the three space axes), attached or detached, raw or gzip.
#include <cmath>

#include "io/nrrd_header.h"
#include "io/volume_headers.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

namespace {

// Kinds (teem's list) that a space axis may have, and those a time axis may.
bool is_space_kind(const std::string& k) { return k == "domain" || k == "space"; }
bool is_time_kind(const std::string& k) { return k == "time" || k == "list" || k == "domain"; }

// Which axes are space: the first three, and a 4th must be time (its kind says so, or it is
// the last axis after three space axes). Other layouts (a vector per voxel first, a time axis
// in the middle) would need the voxels regrouped and are refused by name.
void check_axes(const std::string& path, const detail::NrrdHeader& h) {
  if (h.dimension != 3 && h.dimension != 4)
    throw_file_error(path, "is not 3-D or 4-D (dimension: " + std::to_string(h.dimension) +
                               "); only single-channel volumes and time series can be loaded");
  for (int a = 0; a < 3; ++a) {
    if (!h.kinds.empty() && !is_space_kind(h.kinds[a]) && h.kinds[a] != "???" &&
        h.kinds[a] != "none")
      throw_file_error(path, "axis " + std::to_string(a) + " is of kind '" + h.kinds[a] +
                                 "'; the first three axes must be space (a time axis comes last)");
    if (!h.directions.empty() && !h.directions[a])
      throw_file_error(path, "'space directions' gives axis " + std::to_string(a) +
                                 " as 'none'; the first three axes must be spatial");
  }
  if (h.dimension == 4) {
    if (!h.kinds.empty() && !is_time_kind(h.kinds[3]) && h.kinds[3] != "???" &&
        h.kinds[3] != "none")
      throw_file_error(path, "axis 3 is of kind '" + h.kinds[3] +
                                 "'; a 4th axis must be time (kind 'time' or 'list')");
    if (!h.directions.empty() && h.directions[3])
      throw_file_error(path, "'space directions' gives axis 3 a direction; a 4th axis must be "
                             "time, given as 'none'");
  }
}

}  // namespace

VolumeHeader detail::read_nrrd_volume_header(const std::string& path, const NrrdHeader& h) {
  check_axes(path, h);
  VolumeHeader out;
  out.dims = {h.sizes[0], h.sizes[1], h.sizes[2]};
  out.type = h.type;
  out.time_steps = h.dimension == 4 ? h.sizes[3] : 1;
  if (out.time_steps < 1)
    throw_file_error(path, "'sizes' gives the time axis " + std::to_string(out.time_steps) +
                               " steps");
  if (h.dimension == 4 && !h.spacings.empty() && std::isfinite(h.spacings[3]))
    out.time_spacing = std::abs(h.spacings[3]);
  Geometry& g = out.geometry;
  if (!h.directions.empty()) {
    // Space directions are the index axes in world space, scaled by the spacing.
    Vec3 columns[3];
    for (int a = 0; a < 3; ++a) {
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
  detail::series_bytes(path, Volume::checked_byte_size(out.dims, out.type, path), out.time_steps);
  return out;
}

Volume read_nrrd(const std::string& path, const LoadOptions& options) {
  const detail::NrrdHeader h = detail::read_nrrd_header(path);
  const VolumeHeader vh = detail::read_nrrd_volume_header(path, h);
  Volume v = detail::load_voxels(path, vh.dims, h.type, h.layout, options, vh.time_steps);
  v.set_geometry(vh.geometry);
  return v;
}

}  // namespace isocast
