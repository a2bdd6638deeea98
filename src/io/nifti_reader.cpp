// NIfTI-1 and NIfTI-2 reader (.nii, .nii.gz): niftilib parses the header and says where the
// voxels are; this file checks it, decodes the geometry, and reads the voxels through the shared
// path (io/voxel_data.h) and their values through io/nifti_values.h.
#include <nifti2_io.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <optional>

#include "io/file_util.h"
#include "io/nifti_geometry.h"
#include "io/nifti_values.h"
#include "io/volume_headers.h"
#include "io/voxel_data.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

namespace {

struct NiftiFree {
  void operator()(nifti_image* nim) const { nifti_image_free(nim); }
};
using NiftiPtr = std::unique_ptr<nifti_image, NiftiFree>;

// sform when set, else qform (niftilib has already turned the quaternion into qto_xyz), else
// the pixdim scaling of NIfTI's "method 1" (Analyze compatibility).
Geometry geometry_of(const nifti_image& nim) {
  nifti_dmat44 m{};
  if (nim.sform_code > 0) {
    m = nim.sto_xyz;
  } else if (nim.qform_code > 0) {
    m = nim.qto_xyz;
  } else {
    const double d[3] = {nim.dx, nim.dy, nim.dz};
    for (int a = 0; a < 3; ++a) m.m[a][a] = std::isfinite(d[a]) && d[a] > 0 ? d[a] : 1.0;
  }
  return detail::nifti_geometry(m.m);
}

// niftilib prints its errors to stderr whatever its debug level ("** ERROR:
// nifti_convert_n1hdr2nim: bad dim[0]"), before ours, which name the file. While one lives,
// stderr (the process's fd 2, so other threads' output too) goes to a temporary file, and
// said() tells what niftilib wrote. One at a time, as fd 2 is the process's.
class CapturedStderr {
 public:
  CapturedStderr() : lock_(mutex()) {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(STDERR_FILENO) : -1;
    if (saved_ >= 0 && ::dup2(::fileno(file_), STDERR_FILENO) < 0) restore();
  }
  ~CapturedStderr() {
    restore();
    if (file_) std::fclose(file_);
  }
  CapturedStderr(const CapturedStderr&) = delete;
  CapturedStderr& operator=(const CapturedStderr&) = delete;

  // niftilib's first line without its "** ERROR: function: " prefix ("bad dim[0]"); stderr is
  // stderr again from here on.
  std::string said() {
    restore();
    std::string text;
    char line[512];
    if (file_ && (std::rewind(file_), std::fgets(line, sizeof line, file_))) text = line;
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const std::size_t colon = text.rfind(": ");
    return colon == std::string::npos ? text : text.substr(colon + 2);
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
  }
  std::lock_guard<std::mutex> lock_;
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

// What niftilib said, to follow our own words: "; niftilib: bad dim[0]", or nothing.
std::string reason(CapturedStderr& captured) {
  const std::string said = captured.said();
  return said.empty() ? "" : "; niftilib: " + said;
}

// Where niftilib says the voxels are: in `iname` from byte `iname_offset`, or that many bytes into
// its inflated data when it is gzipped, in the file's byte order.
detail::DataLayout data_layout(const nifti_image& nim) {
  detail::DataLayout layout;
  layout.file = nim.iname;
  if (detail::to_lower(layout.file).ends_with(".gz")) {
    layout.compression = detail::Compression::Zlib;
    layout.skip = std::uint64_t(nim.iname_offset);
  } else {
    layout.offset = std::uint64_t(nim.iname_offset);
  }
  // byteorder is the file's, in niftilib's terms (nifti_short_order() is the host's).
  layout.big_endian = detail::host_is_big_endian() != (nim.byteorder != nifti_short_order());
  return layout;
}

// What the header says, checked, with niftilib's image (header only) to load from.
struct NiftiFile {
  NiftiPtr nim;
  VolumeHeader header;
  ScalarType stored = ScalarType::UInt8;
  detail::NiftiScaling scaling;
};

NiftiFile open_nifti(const std::string& path) {
  detail::require_file(path);
  nifti_set_debug_level(0);       // its notes; its errors it prints anyway (CapturedStderr)
  nifti_set_allow_upper_fext(1);  // load_volume accepts .NII.GZ as well
  NiftiFile f;
  {
    CapturedStderr captured;
    f.nim.reset(nifti_image_read(path.c_str(), 0));
    if (!f.nim)
      throw_file_error(path, "not a readable NIfTI-1 or NIfTI-2 file (bad or truncated header" +
                                 reason(captured) + ")");
  }
  const nifti_image& nim = *f.nim;
  const std::int64_t* dim = nim.dim;
  if (dim[0] < 3 || dim[0] > 7)
    throw_file_error(path, "is not a volume (dim[0] = " + std::to_string(dim[0]) +
                               "); only 3-D volumes and 4-D time series can be loaded");
  for (std::int64_t a = 5; a <= dim[0]; ++a)
    if (dim[a] > 1)
      throw_file_error(path, "has more than 4 dimensions (dim[" + std::to_string(a) + "] = " +
                                 std::to_string(dim[a]) +
                                 "); only 3-D volumes and 4-D time series (dim[4]) can be loaded");
  const std::optional<ScalarType> stored = detail::nifti_scalar_type(nim.datatype);
  if (!stored)
    throw_file_error(path, std::string("unsupported scalar type '") +
                               nifti_datatype_to_string(nim.datatype) + "'");
  f.stored = *stored;
  f.header.dims = {nim.nx, nim.ny, nim.nz};
  f.header.time_steps = dim[0] >= 4 && dim[4] > 1 ? dim[4] : 1;
  if (f.header.time_steps > 1 && std::isfinite(nim.dt) && nim.dt > 0) f.header.time_spacing = nim.dt;
  detail::series_bytes(path, Volume::checked_byte_size(f.header.dims, f.stored, path),
                       f.header.time_steps);
  f.scaling = {nim.scl_slope, nim.scl_inter};
  f.header.type = f.scaling.value_type(f.stored);
  f.header.geometry = geometry_of(nim);
  const Vec3& o = f.header.geometry.origin;
  if (!std::isfinite(o.x + o.y + o.z))
    throw_file_error(path, "the transform's offset (origin) is not finite");
  if (!nim.iname) throw_file_error(path, "niftilib found no file holding its voxels");
  return f;
}

}  // namespace

VolumeHeader detail::read_nifti_header(const std::string& path) { return open_nifti(path).header; }

Volume read_nifti(const std::string& path, const LoadOptions& options) {
  NiftiFile f = open_nifti(path);
  const VolumeHeader& h = f.header;
  detail::check_time_step(path, options.time_step, h.time_steps);
  const VoxelBox box = detail::box_to_read(options, h.dims, path);
  const std::size_t bytes = Volume::checked_byte_size(box.size, f.stored, path);
  // Scaling into a new float buffer holds both while converting.
  const std::size_t out_bytes = Volume::checked_byte_size(box.size, h.type, path);
  detail::check_memory_limit(path, h.type == f.stored ? bytes : bytes + out_bytes, options);

  // The shared path reads only a box's rows, or inflates only up to its end. niftilib's own
  // load is not used: it looks for the voxels again by name, and finds scan.nii's beside a
  // scan.nii.gz whose header it read (a fuzzer found the two reads differing).
  Volume v = detail::nifti_values(
      detail::load_voxels(path, h.dims, f.stored, data_layout(*f.nim), options, h.time_steps),
      f.scaling, path);
  v.set_geometry(h.geometry);
  return v;
}

}  // namespace isocast
