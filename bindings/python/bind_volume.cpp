// isocast.Volume: numpy arrays wrapped without a copy where the layout allows, the geometry, the
// built-in volumes and suggested isovalues.
//
// Memory order: the C++ Volume keeps x (index i) fastest. A C-order numpy array indexed
// [z, y, x] and a Fortran-order array indexed [x, y, z] both have that layout, so both are
// wrapped as they are; the Volume's shared_ptr owner holds a reference to the array.
#include <cmath>
#include <sstream>

#include "bindings.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/histogram.h"

namespace isocast::python {
namespace {

const char* const kSupported = "uint8, int8, uint16, int16, uint32, int32, float32, float64";

std::optional<ScalarType> scalar_type_of(const py::dtype& d) {
  const char kind = d.kind();
  const auto size = d.itemsize();
  if (kind == 'u') {
    if (size == 1) return ScalarType::UInt8;
    if (size == 2) return ScalarType::UInt16;
    if (size == 4) return ScalarType::UInt32;
  } else if (kind == 'i') {
    if (size == 1) return ScalarType::Int8;
    if (size == 2) return ScalarType::Int16;
    if (size == 4) return ScalarType::Int32;
  } else if (kind == 'f') {
    if (size == 4) return ScalarType::Float32;
    if (size == 8) return ScalarType::Float64;
  }
  return std::nullopt;
}

std::string shape_string(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

std::string strides_string(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.strides(i);
  s << ")";
  return s.str();
}

PyVolume from_numpy(py::object object, Vec3 spacing, Vec3 origin, std::optional<Mat3> orientation,
                    const std::string& name) {
  py::module_ np = py::module_::import("numpy");
  py::array a = py::isinstance<py::array>(object) ? py::reinterpret_borrow<py::array>(object)
                                                  : py::array(np.attr("asarray")(object));
  if (a.ndim() == 4)
    throw InputError(name + ": a 4-D array (shape " + shape_string(a) +
                     ") is a time series [t, z, y, x]: wrap one step, array[t], or pass the "
                     "array to render() with time=t");
  if (a.ndim() != 3)
    throw InputError(name +
                     ": expected a 3-D array ([z, y, x] in C order or [x, y, z] in "
                     "Fortran order), got shape " +
                     shape_string(a));
  const auto type = scalar_type_of(a.dtype());
  if (!type)
    throw InputError(name + ": dtype " + py::str(a.dtype()).cast<std::string>() +
                     " is not supported; use one of " + kSupported +
                     " (for example array.astype(numpy.float32))");

  using api = py::detail::npy_api;
  const int flags = a.flags();
  const bool c_order = flags & api::NPY_ARRAY_C_CONTIGUOUS_;
  const bool f_order = flags & api::NPY_ARRAY_F_CONTIGUOUS_;
  const bool aligned = flags & api::NPY_ARRAY_ALIGNED_;
  const bool native = a.dtype().attr("isnative").cast<bool>();
  // C order wins when both hold (an axis of length 1): numpy's default indexing.
  bool fortran = !c_order && f_order;
  if (!(c_order || f_order) || !aligned || !native) {
    // Other strides: copy once into the order the strides are closest to (x is the axis with
    // the smallest stride: the first one means [x, y, z], otherwise [z, y, x]).
    if (!c_order && !f_order) fortran = std::abs(a.strides(0)) < std::abs(a.strides(2));
    std::string why = !(c_order || f_order)
                          ? "its strides " + strides_string(a) + " are neither C nor Fortran order"
                      : !aligned ? "its data is not aligned"
                                 : "its byte order is not the machine's";
    warn_copy(name + ": copied the array once (" + std::to_string(a.nbytes()) + " bytes) into " +
              (fortran ? "Fortran order, indexed [x, y, z]" : "C order, indexed [z, y, x]") +
              ", because " + why);
    a = np.attr(fortran ? "asfortranarray" : "ascontiguousarray")(
        a, py::arg("dtype") = a.dtype().attr("newbyteorder")("="));
  }

  const Dims dims =
      fortran ? Dims{a.shape(0), a.shape(1), a.shape(2)} : Dims{a.shape(2), a.shape(1), a.shape(0)};
  Volume::checked_byte_size(dims, *type, name);
  Geometry g;
  g.spacing = spacing;
  g.origin = origin;
  if (orientation) {
    for (int c = 0; c < 3; ++c) {
      const double len = length(orientation->column(c));
      if (!(std::abs(len - 1) < 1e-3))
        throw InputError(name + ": orientation column " + std::to_string(c) + " has length " +
                         std::to_string(len) +
                         "; columns are unit directions of the index axes x, y, z (divide an "
                         "affine's columns by the spacing)");
    }
    g.direction = *orientation;
  }
  PyVolume out;
  out.fortran = fortran;
  out.writeable = a.writeable();
  out.volume = Volume::wrap(dims, *type, const_cast<void*>(a.data()), keep_alive(a));
  out.volume.source = name;
  out.volume.set_geometry(g);
  return out;
}

py::array to_numpy(const PyVolume& pv, std::optional<std::string> order) {
  const std::string o = order.value_or(pv.fortran ? "F" : "C");
  if (o != "C" && o != "F") throw InputError("to_numpy: order must be 'C' or 'F', got '" + o + "'");
  const Volume& v = pv.volume;
  const auto s = static_cast<py::ssize_t>(scalar_size(v.type()));
  const Dims& d = v.dims();
  std::vector<py::ssize_t> shape, strides;
  if (o == "C") {
    shape = {d[2], d[1], d[0]};
    strides = {s * d[1] * d[0], s * d[0], s};
  } else {
    shape = {d[0], d[1], d[2]};
    strides = {s, s * d[0], s * d[0] * d[1]};
  }
  // The view's base keeps a copy of the Volume, which keeps the memory's owner.
  auto* keep = new Volume(v);
  py::capsule base(keep, [](void* p) { delete static_cast<Volume*>(p); });
  py::array a(dtype_of(v.type()), shape, strides, keep->data(), base);
  if (!pv.writeable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

void set_geometry(PyVolume& pv, std::optional<Vec3> spacing, std::optional<Vec3> origin,
                  std::optional<Mat3> direction) {
  Geometry g = pv.volume.geometry();
  if (spacing) g.spacing = *spacing;
  if (origin) g.origin = *origin;
  if (direction) g.direction = *direction;
  pv.volume.set_geometry(g);
}

py::array affine(const Volume& v) {
  const Mat3 m = v.index_to_world();
  const Vec3 o = v.geometry().origin;
  py::array_t<double> a({4, 4});
  auto w = a.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) w(r, c) = r == 3 ? (c == 3 ? 1 : 0) : c == 3 ? o[r] : m(r, c);
  return a;
}

}  // namespace

void bind_volume(py::module_& m) {
  py::class_<PyVolume>(m, "Volume",
                       "A 3-D grid of scalars in its stored type, with its geometry. World space "
                       "is patient RAS in mm; voxel (i, j, k) = (x, y, z) lies at origin + "
                       "direction @ (spacing * (i, j, k)), x fastest in memory. Copies of a "
                       "Volume share the voxels.")
      .def_static("from_numpy", &from_numpy, py::arg("array"), py::arg("spacing") = Vec3{1, 1, 1},
                  py::arg("origin") = Vec3{0, 0, 0}, py::arg("orientation") = py::none(),
                  py::arg("name") = "numpy array",
                  R"(Wraps a 3-D numpy array as a Volume, without a copy where it can.

A C-order array is indexed [z, y, x] (as SimpleITK's GetArrayFromImage gives), a Fortran-order
array [x, y, z] (as nibabel's dataobj usually is): both are wrapped as they are, and the Volume
keeps a reference to the array, so changes to it are seen by later renders. Any other strides,
unaligned data or a non-native byte order are copied once, with a CopyWarning.

dtype: uint8, int8, uint16, int16, uint32, int32, float32 or float64.
spacing: mm between voxel centres along x, y, z (the index axes, whatever the array's order).
origin: world (RAS, mm) position of voxel (0, 0, 0).
orientation: 3x3, column c the unit world direction of index axis c (None: identity). For a
  NIfTI/nibabel affine A: spacing = norms of A[:3, :3]'s columns, orientation = A[:3, :3] / spacing,
  origin = A[:3, 3].
name: the volume's source, for messages and stats.
Raises InputError for another dtype, a shape that is not 3-D or has an empty axis, a
non-positive spacing or a singular or non-unit orientation.)")
      .def("to_numpy", &to_numpy, py::arg("order") = py::none(),
           R"(The voxels as a numpy array that views the Volume's memory (no copy).

order: 'C' gives shape (z, y, x), 'F' gives shape (x, y, z); None (default) the order the
Volume was made from ('F' for a Fortran array, else 'C'). The view keeps the memory alive and is
read-only when the array the Volume wraps was.)")
      .def(
          "modified", [](PyVolume& v) { v.volume.modified(); },
          "Tells the Volume its voxels were changed in place (through the numpy array it wraps): "
          "what renderers derived from them (the GL texture, the range) is made again.")
      .def_property_readonly(
          "dims",
          [](const PyVolume& v) {
            return py::make_tuple(v.volume.dims()[0], v.volume.dims()[1], v.volume.dims()[2]);
          },
          "Voxels along x, y, z (index axes i, j, k; x fastest in memory).")
      .def_property_readonly(
          "dtype", [](const PyVolume& v) { return dtype_of(v.volume.type()); },
          "The stored scalar type as a numpy dtype.")
      .def_property(
          "spacing", [](const PyVolume& v) { return v.volume.geometry().spacing; },
          [](PyVolume& v, Vec3 s) { set_geometry(v, s, std::nullopt, std::nullopt); },
          "mm between voxel centres along x, y, z; every value > 0.")
      .def_property(
          "origin", [](const PyVolume& v) { return v.volume.geometry().origin; },
          [](PyVolume& v, Vec3 o) { set_geometry(v, std::nullopt, o, std::nullopt); },
          "World (RAS, mm) position of voxel (0, 0, 0).")
      .def_property(
          "direction", [](const PyVolume& v) { return v.volume.geometry().direction; },
          [](PyVolume& v, Mat3 d) { set_geometry(v, std::nullopt, std::nullopt, d); },
          "3x3 array: column c is the unit world direction of index axis c.")
      .def_property(
          "source", [](const PyVolume& v) { return v.volume.source; },
          [](PyVolume& v, std::string s) { v.volume.source = std::move(s); },
          "The file, built-in or name the volume came from (for messages and stats).")
      .def_property_readonly(
          "affine", [](const PyVolume& v) { return affine(v.volume); },
          "4x4 index-to-world matrix (RAS, mm), as nibabel's img.affine.")
      .def(
          "range",
          [](const PyVolume& v) {
            const ValueRange r = v.volume.range();
            return py::make_tuple(r.min, r.max);
          },
          "(min, max) of the stored values, computed once and cached (it does not see later "
          "changes to the array).")
      .def(
          "world_bounds",
          [](const PyVolume& v) {
            Vec3 lo, hi;
            v.volume.world_bounds(lo, hi);
            return py::make_tuple(lo, hi);
          },
          "(lo, hi): the world-space bounding box of the voxel centres.")
      .def(
          "value",
          [](const PyVolume& v, std::int64_t i, std::int64_t j, std::int64_t k) {
            const Dims& d = v.volume.dims();
            if (i < 0 || j < 0 || k < 0 || i >= d[0] || j >= d[1] || k >= d[2])
              throw py::index_error("voxel index outside the volume");
            return v.volume.value(i, j, k);
          },
          py::arg("i"), py::arg("j"), py::arg("k"), "The value at voxel (i, j, k) = (x, y, z).")
      .def_property_readonly(
          "nbytes", [](const PyVolume& v) { return v.volume.byte_size(); }, "Bytes of voxels.")
      .def("__repr__", [](const PyVolume& v) {
        const Dims& d = v.volume.dims();
        const Vec3& s = v.volume.geometry().spacing;
        std::ostringstream o;
        o << "<isocast.Volume '" << v.volume.source << "' " << d[0] << "x" << d[1] << "x" << d[2]
          << " " << scalar_name(v.volume.type()) << ", spacing (" << s.x << ", " << s.y << ", "
          << s.z << ") mm>";
        return o.str();
      });

  py::class_<BuiltinVolume>(m, "BuiltinVolume",
                            "A procedural float32 volume with known answers (make_builtin).")
      .def_property_readonly(
          "volume",
          [](const BuiltinVolume& b) {
            return PyVolume{b.volume, false, true};
          },
          "The Volume (unit spacing, centred on the world origin).")
      .def_readonly("surfaces", &BuiltinVolume::surfaces, "Sensible default isosurfaces.")
      .def_readonly("description", &BuiltinVolume::description, "What it is, in words.")
      .def_readonly("sphere_center", &BuiltinVolume::sphere_center,
                    "Sphere: the exact isosurface's centre (world mm).")
      .def_readonly("sphere_radius", &BuiltinVolume::sphere_radius,
                    "Sphere: the exact isosurface's radius (mm); 0 for the others.")
      .def_readonly("min_feature_radius", &BuiltinVolume::min_feature_radius,
                    "Filaments, blobs: the thinnest feature's radius (mm).")
      .def("__repr__", [](const BuiltinVolume& b) {
        return "<isocast.BuiltinVolume '" + b.volume.source + "': " + b.description + ">";
      });

  m.def(
      "make_builtin",
      [](const std::string& name, int size, double time) { return make_builtin(name, size, time); },
      py::arg("name"), py::arg("size") = 128, py::arg("time") = 0.0,
        "A procedural volume with `size` voxels per axis: one of builtin_names(). `time` "
        "animates the ones that move (metaballs: one period is 0..1). Raises InputError for an "
        "unknown name.");
  m.def("builtin_names", &builtin_names, "The built-in volumes' names (sphere, torus, ...).");
  m.def(
      "suggest_isovalues",
      [](const PyVolume& v, int count) {
        return suggest_isovalues(compute_histogram(v.volume), count);
      },
      py::arg("volume"), py::arg("count") = 2,
      "Isovalues that separate the histogram's main populations (Otsu over the non-background "
      "voxels), as `isocast info` suggests; the CLI renders the first when --iso is not given.");
}

}  // namespace isocast::python
