// Readers and writers: volumes through the C++ readers (NRRD, MetaImage, NIfTI, raw), PNG and
// depth images from numpy arrays.
#include <cstring>

#include "bindings.h"
#include "isocast/error.h"
#include "isocast/io.h"
#include "isocast/series.h"

namespace isocast::python {
namespace {

ScalarType parse_scalar_type(const std::string& name) {
  for (ScalarType t :
       {ScalarType::UInt8, ScalarType::Int8, ScalarType::UInt16, ScalarType::Int16,
        ScalarType::UInt32, ScalarType::Int32, ScalarType::Float32, ScalarType::Float64})
    if (name == scalar_name(t)) return t;
  throw InputError("raw_dtype '" + name +
                   "': expected uint8, int8, uint16, int16, uint32, int32, float32 or float64");
}

PyVolume load(const std::string& path, std::optional<std::array<std::int64_t, 3>> raw_dims,
              const std::string& raw_dtype, Vec3 raw_spacing, bool raw_big_endian,
              std::size_t raw_header_bytes, std::size_t memory_limit, std::int64_t time) {
  LoadOptions o;
  o.memory_limit = memory_limit;
  o.time_step = time;
  if (raw_dims) {
    RawOptions r;
    r.dims = *raw_dims;
    r.type = parse_scalar_type(raw_dtype);
    r.big_endian = raw_big_endian;
    r.header_bytes = raw_header_bytes;
    r.spacing = raw_spacing;
    o.raw = r;
  }
  PyVolume out;
  {
    py::gil_scoped_release nogil;
    out.volume = load_volume(path, o);
  }
  return out;
}

// An (H, W, 4) or (H, W, 3) uint8 array as an image; RGB gets alpha 255.
Image<Rgba8> rgba_image(const py::array& object) {
  auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(object);
  if (!a || !py::isinstance<py::array_t<std::uint8_t>>(object))
    throw InputError("write_png: expected a uint8 array of shape (H, W, 4) or (H, W, 3)");
  if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 || a.shape(1) < 1)
    throw InputError("write_png: expected shape (H, W, 4) or (H, W, 3)");
  if (a.shape(0) > 65535 || a.shape(1) > 65535)
    throw InputError("write_png: image larger than 65535 pixels per side");
  Image<Rgba8> img(int(a.shape(1)), int(a.shape(0)));
  const int channels = int(a.shape(2));
  const std::uint8_t* p = a.data();
  for (std::size_t i = 0; i < img.pixels.size(); ++i, p += channels)
    img.pixels[i] = {p[0], p[1], p[2], channels == 4 ? p[3] : std::uint8_t(255)};
  return img;
}

}  // namespace

void bind_io(py::module_& m) {
  m.def("load", &load, py::arg("path"), py::arg("raw_dims") = py::none(),
        py::arg("raw_dtype") = "uint8", py::arg("raw_spacing") = Vec3{1, 1, 1},
        py::arg("raw_big_endian") = false, py::arg("raw_header_bytes") = 0,
        py::arg("memory_limit") = 0, py::arg("time") = 0,
        R"(Reads a volume with the C++ readers: NRRD (.nrrd, .nhdr), MetaImage (.mha, .mhd),
NIfTI-1/2 (.nii, .nii.gz), DICOM (a file or a folder), or raw when raw_dims=(x, y, z) is given
(with raw_dtype, raw_spacing, raw_big_endian and raw_header_bytes, the bytes to skip). World
space is RAS: LPS formats are converted on load. memory_limit: refuse volumes over this many
bytes (0: the machine's memory). time: the step to read of a 4-D file (a NIfTI with dim[4] > 1,
a NRRD with a time axis, a DICOM series with temporal positions); load_series() gives them all.
Raises InputError naming the file and the problem (missing, truncated, corrupt).)");
  py::class_<VolumeSeries>(m, "Series",
                           "The time steps of a 4-D file, of a series of files or of a moving "
                           "built-in, each read when asked for: series[t] or series.load(t).")
      .def_property_readonly("steps", &VolumeSeries::steps)
      .def("__len__", &VolumeSeries::steps)
      .def_property_readonly("source", &VolumeSeries::source)
      .def_property_readonly(
          "dims",
          [](const VolumeSeries& s) {
            const Dims& d = s.header().dims;
            return py::make_tuple(d[0], d[1], d[2]);
          },
          "Each step's voxels per axis (x, y, z).")
      .def("step_source", &VolumeSeries::step_source, py::arg("t"),
           "Where step t comes from: its file, and its step in a 4-D file.")
      .def(
          "load",
          [](const VolumeSeries& s, std::int64_t t) {
            PyVolume out;
            py::gil_scoped_release nogil;
            out.volume = s.load(t);
            return out;
          },
          py::arg("t"), "Reads step t (InputError when there is no such step).")
      .def(
          "__getitem__",
          [](const VolumeSeries& s, std::int64_t t) {
            if (t < 0) t += s.steps();  // Python's negative indices
            if (t < 0 || t >= s.steps()) throw py::index_error(s.source() + ": no step there");
            PyVolume out;
            py::gil_scoped_release nogil;
            out.volume = s.load(t);
            return out;
          },
          py::arg("t"));
  m.def(
      "load_series",
      [](const std::string& spec, std::size_t memory_limit) {
        LoadOptions o;
        o.memory_limit = memory_limit;
        py::gil_scoped_release nogil;
        return VolumeSeries::open(spec, o);
      },
      py::arg("spec"), py::arg("memory_limit") = 0,
      R"(Opens a time series without reading its voxels: a 4-D file (or a 3-D one, one step), a
pattern of files ('phase_*.nrrd') or a folder of volume files of one format, in natural order
(t2 before t10). Every file must share the first's dimensions, spacing and orientation
(InputError naming the one that differs).)");
  m.def("builtin_series", &builtin_series, py::arg("name"), py::arg("size") = 128,
        py::arg("steps") = kDefaultBuiltinSteps,
        "A built-in volume cut into `steps` time steps (metaballs, balloon move; others have one).");
  m.def(
      "write_nrrd",
      [](const PyVolume& v, const std::string& path, bool gzip) {
        const Volume volume = v.volume;
        py::gil_scoped_release nogil;
        write_nrrd(volume, path, gzip);
      },
      py::arg("volume"), py::arg("path"), py::arg("gzip") = true,
      "Writes an NRRD with attached header (gzip encoding when gzip), geometry as RAS space "
      "directions; isocast.load reads it back exactly.");
  m.def(
      "write_png",
      [](const std::string& path, const py::array& rgba) {
        const Image<Rgba8> img = rgba_image(rgba);
        py::gil_scoped_release nogil;
        write_png(path, img);
      },
      py::arg("path"), py::arg("rgba"),
      "Writes an (H, W, 4) RGBA or (H, W, 3) RGB uint8 array as an 8-bit RGBA PNG, row 0 at "
      "the top.");
  m.def(
      "write_depth",
      [](const std::string& path, const py::array& depth) {
        auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(depth);
        if (!a || a.ndim() != 2 || a.shape(0) < 1 || a.shape(1) < 1 || a.shape(0) > 65535 ||
            a.shape(1) > 65535)
          throw InputError("write_depth: expected a 2-D float array (H, W)");
        Image<float> img(int(a.shape(1)), int(a.shape(0)));
        std::memcpy(img.pixels.data(), a.data(), img.pixels.size() * sizeof(float));
        py::gil_scoped_release nogil;
        write_depth(path, img);
      },
      py::arg("path"), py::arg("depth"),
      "Writes an (H, W) float depth image, .pfm or .nrrd by the extension; misses are +inf.");
  m.def(
      "read_depth",
      [](const std::string& path) {
        Image<float> img;
        {
          py::gil_scoped_release nogil;
          img = read_depth(path);
        }
        py::array_t<float> a({py::ssize_t(img.height), py::ssize_t(img.width)});
        if (!img.pixels.empty())
          std::memcpy(a.mutable_data(), img.pixels.data(), img.pixels.size() * sizeof(float));
        return a;
      },
      py::arg("path"),
      "Reads a depth image written by write_depth or the CLI's --depth (.pfm, .nrrd) as an "
      "(H, W) float32 array, row 0 at the top.");
}

}  // namespace isocast::python
