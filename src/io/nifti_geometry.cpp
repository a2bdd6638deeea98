#include "io/nifti_geometry.h"

namespace isocast::detail {

Geometry nifti_geometry(const double (*rows)[4]) {
  Geometry g;
  Vec3 columns[3];
  for (int a = 0; a < 3; ++a) {
    const Vec3 c{rows[0][a], rows[1][a], rows[2][a]};
    g.spacing[a] = length(c);
    columns[a] = g.spacing[a] > 0 ? c / g.spacing[a] : Vec3{};
  }
  g.direction = Mat3::from_columns(columns[0], columns[1], columns[2]);
  g.origin = {rows[0][3], rows[1][3], rows[2][3]};
  return g;
}

}  // namespace isocast::detail
