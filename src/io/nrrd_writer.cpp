// NRRD writer: attached header, RAS space directions, raw or gzip data.
#include <cstdio>

#include "io/file_util.h"
#include "io/nrrd_header.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

namespace detail {

void write_nrrd_file(const std::string& path, const std::string& fields, const void* data,
                     std::size_t bytes, bool gzip) {
  File out = File::create(path);
  // Data goes out in host order, which the header then names (little on every target we build).
  const std::string header = "NRRD0004\n" + fields +
                             "endian: " + (host_is_big_endian() ? "big" : "little") +
                             "\nencoding: " + (gzip ? "gzip" : "raw") + "\n\n";
  out.write(header.data(), header.size());
  if (gzip)
    write_gzip(out, data, bytes);
  else
    out.write(data, bytes);
  out.close();
}

}  // namespace detail

namespace {

// %.17g: doubles survive the text round trip exactly.
std::string vector_text(Vec3 v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.17g,%.17g,%.17g)", v.x, v.y, v.z);
  return buf;
}

}  // namespace

void write_nrrd(const Volume& volume, const std::string& path, bool gzip) {
  if (volume.empty()) throw_file_error(path, "cannot write an empty volume");
  const Geometry& g = volume.geometry();
  const Dims& d = volume.dims();
  std::string fields =
      std::string("type: ") + detail::nrrd_type_name(volume.type()) +
      "\ndimension: 3\nspace: right-anterior-superior\nsizes: " + std::to_string(d[0]) + " " +
      std::to_string(d[1]) + " " + std::to_string(d[2]) + "\nspace directions:";
  for (int a = 0; a < 3; ++a) {
    fields += ' ';
    fields += vector_text(g.direction.column(a) * g.spacing[a]);
  }
  fields += "\nkinds: domain domain domain\nspace origin: " + vector_text(g.origin) + "\n";
  detail::write_nrrd_file(path, fields, volume.data(), volume.byte_size(), gzip);
}

}  // namespace isocast
