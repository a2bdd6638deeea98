// Shared pieces of the Python module: the wrapper types the bound classes hold, conversions of
// the small math types to tuples and numpy arrays, and the per-file bind functions.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "isocast/math.h"
#include "isocast/render.h"
#include "isocast/volume.h"

namespace isocast::python {

namespace py = pybind11;

// A Volume as Python sees it. `fortran` remembers whether it came from an [x, y, z] Fortran
// array, so to_numpy() hands back the same indexing by default; `writeable` whether the
// memory may be written through the views to_numpy() gives.
struct PyVolume {
  Volume volume;
  bool fortran = false;
  bool writeable = true;
};

// A rendered frame; the numpy arrays it hands out are views whose base is the Python Frame.
struct PyFrame {
  Frame frame;
  std::string volume_source;  // the CLI's stats key "volume"
};

// A shared_ptr owner that holds a Python reference and drops it under the GIL, whichever thread
// lets the last Volume go.
std::shared_ptr<void> keep_alive(py::object object);

// Raises isocast.CopyWarning with `message`; throws error_already_set when warnings are errors.
void warn_copy(const std::string& message);

py::dtype dtype_of(ScalarType type);
// An (H, W, channels) or (H, W) view into `pixels`, kept alive by `base`.
py::array image_view(py::dtype dtype, int width, int height, int channels, const void* pixels,
                     py::handle base);
// An (H, W, 4) uint8 array owning a copy of `image`.
py::array rgba_array(const Image<Rgba8>& image);

void bind_volume(py::module_& m);
void bind_render(py::module_& m);
void bind_io(py::module_& m);

}  // namespace isocast::python

// Vec3 <-> a sequence of 3 numbers (returned as a tuple); Mat3 <-> a 3x3 array (returned as a
// numpy array, rows and columns as in math.h); Rgba <-> 3 or 4 numbers in 0..1.
namespace pybind11::detail {

template <>
struct type_caster<isocast::Vec3> {
  PYBIND11_TYPE_CASTER(isocast::Vec3, const_name("tuple[float, float, float]"));
  bool load(handle src, bool convert) {
    if (!src || PyUnicode_Check(src.ptr()) || !PySequence_Check(src.ptr())) return false;
    auto seq = reinterpret_borrow<sequence>(src);
    if (seq.size() != 3) return false;
    for (int i = 0; i < 3; ++i) {
      make_caster<double> c;
      if (!c.load(seq[i], convert)) return false;
      value[i] = cast_op<double>(c);
    }
    return true;
  }
  static handle cast(const isocast::Vec3& v, return_value_policy, handle) {
    return make_tuple(v.x, v.y, v.z).release();
  }
};

template <>
struct type_caster<isocast::Rgba> {
  PYBIND11_TYPE_CASTER(isocast::Rgba, const_name("tuple[float, float, float, float]"));
  bool load(handle src, bool convert) {
    if (!src || PyUnicode_Check(src.ptr()) || !PySequence_Check(src.ptr())) return false;
    auto seq = reinterpret_borrow<sequence>(src);
    if (seq.size() != 3 && seq.size() != 4) return false;
    float c[4] = {1, 1, 1, 1};
    for (size_t i = 0; i < seq.size(); ++i) {
      make_caster<float> f;
      if (!f.load(seq[i], convert)) return false;
      c[i] = cast_op<float>(f);
    }
    value = {c[0], c[1], c[2], c[3]};
    return true;
  }
  static handle cast(const isocast::Rgba& c, return_value_policy, handle) {
    return make_tuple(c.r, c.g, c.b, c.a).release();
  }
};

template <>
struct type_caster<isocast::Mat3> {
  PYBIND11_TYPE_CASTER(isocast::Mat3, const_name("numpy.ndarray[3, 3]"));
  bool load(handle src, bool convert) {
    if (!src || src.is_none()) return false;
    if (!convert && !array_t<double>::check_(src)) return false;
    auto a = array_t<double, array::c_style | array::forcecast>::ensure(src);
    if (!a || a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) return false;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) value(r, c) = a.at(r, c);
    return true;
  }
  static handle cast(const isocast::Mat3& m, return_value_policy, handle) {
    array_t<double> a({3, 3});
    auto w = a.mutable_unchecked<2>();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) w(r, c) = m(r, c);
    return a.release();
  }
};

}  // namespace pybind11::detail
