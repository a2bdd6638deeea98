// Headerless raw volumes: the user gives dimensions, type, byte order, header size and spacing.
#include "io/voxel_data.h"
#include "isocast/io.h"

namespace isocast {

Volume read_raw(const std::string& path, const RawOptions& raw, const LoadOptions& options) {
  detail::DataLayout layout;
  layout.file = path;
  layout.offset = raw.header_bytes;
  layout.big_endian = raw.big_endian;
  // The file size is the only check on the user's dimensions, so it must match exactly.
  layout.exact_size = true;
  Volume v = detail::load_voxels(path, raw.dims, raw.type, layout, options);
  Geometry g;
  g.spacing = raw.spacing;
  v.set_geometry(g);
  return v;
}

}  // namespace isocast
