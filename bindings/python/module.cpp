// The isocast Python module: exceptions, shared helpers, and the entry point that binds the
// volume, render and io parts (one file each).
#include <cstring>

#include "bindings.h"
#include "isocast/error.h"

namespace isocast::python {
namespace {

PyObject* copy_warning = nullptr;  // isocast.CopyWarning, created at import

}  // namespace

std::shared_ptr<void> keep_alive(py::object object) {
  PyObject* p = object.release().ptr();
  return std::shared_ptr<void>(p, [](void* q) {
    if (!Py_IsInitialized()) return;  // the interpreter is gone: nothing left to release
    py::gil_scoped_acquire gil;
    Py_DECREF(static_cast<PyObject*>(q));
  });
}

void warn_copy(const std::string& message) {
  if (PyErr_WarnEx(copy_warning, message.c_str(), 2) != 0) throw py::error_already_set();
}

py::dtype dtype_of(ScalarType type) {
  switch (type) {
    case ScalarType::UInt8:
      return py::dtype::of<std::uint8_t>();
    case ScalarType::Int8:
      return py::dtype::of<std::int8_t>();
    case ScalarType::UInt16:
      return py::dtype::of<std::uint16_t>();
    case ScalarType::Int16:
      return py::dtype::of<std::int16_t>();
    case ScalarType::UInt32:
      return py::dtype::of<std::uint32_t>();
    case ScalarType::Int32:
      return py::dtype::of<std::int32_t>();
    case ScalarType::Float32:
      return py::dtype::of<float>();
    case ScalarType::Float64:
      return py::dtype::of<double>();
  }
  return py::dtype::of<std::uint8_t>();
}

py::array image_view(py::dtype dtype, int width, int height, int channels, const void* pixels,
                     py::handle base) {
  const auto item = static_cast<py::ssize_t>(dtype.itemsize());
  std::vector<py::ssize_t> shape{height, width}, strides{item * channels * width, item * channels};
  if (channels > 1) {
    shape.push_back(channels);
    strides.push_back(item);
  }
  return py::array(dtype, shape, strides, pixels, base);
}

py::array rgba_array(const Image<Rgba8>& image) {
  static_assert(sizeof(Rgba8) == 4);
  py::array_t<std::uint8_t> a(
      {py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(4)});
  if (!image.pixels.empty())
    std::memcpy(a.mutable_data(), image.pixels.data(), image.pixels.size() * sizeof(Rgba8));
  return a;
}

}  // namespace isocast::python

PYBIND11_MODULE(_isocast, m) {
  namespace py = pybind11;
  using namespace isocast::python;
  m.doc() =
      "isocast: isosurfaces of volume data by ray casting, the plain ray caster (baseline) and "
      "the two-pass adaptive method of Belyaev et al. (2018). The C++ library's API with its "
      "names; volumes wrap numpy arrays without a copy and frames come back as numpy arrays.";
  m.attr("__version__") = ISOCAST_VERSION;

  auto& input_error =
      py::register_exception<isocast::InputError>(m, "InputError", PyExc_ValueError);
  input_error.attr("__module__") = "isocast";
  input_error.attr("__doc__") =
      "Bad input (a file, an argument, an array, a resource limit): the C++ library's "
      "isocast::InputError, with its message naming what and where. A ValueError.";
  copy_warning = PyErr_NewExceptionWithDoc(
      "isocast.CopyWarning",
      "Volume.from_numpy had to copy the array (strides other than C or Fortran order, "
      "unaligned data or a non-native byte order).",
      PyExc_UserWarning, nullptr);
  if (!copy_warning) throw py::error_already_set();
  m.attr("CopyWarning") = py::reinterpret_borrow<py::object>(copy_warning);

  // RenderSettings() with the adaptive n: the defaults of render() and of the CLI.
  m.attr("DEFAULT_ADAPTIVE_N") = isocast::kDefaultAdaptiveN;
#ifdef ISOCAST_HAS_GL
  m.attr("HAS_GL") = true;
#else
  m.attr("HAS_GL") = false;
#endif

  bind_volume(m);
  bind_render(m);
  bind_io(m);
}
