// VolumeSeries: which files (and steps in them) a spec names, their headers checked against
// the first's, and each step read on demand.
#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "io/file_util.h"
#include "io/volume_headers.h"
#include "io/voxel_data.h"
#include "isocast/error.h"
#include "isocast/series.h"

namespace isocast {

namespace fs = std::filesystem;

namespace {

// The formats a series of files may be in (a header each); none for other files (a folder's
// notes, detached data files, DICOM slices, which are one volume's, not steps).
std::optional<detail::Format> series_format(const std::string& path) {
  const std::optional<detail::Format> f = detail::format_of_name(path);
  if (f == detail::Format::Nrrd || f == detail::Format::MetaImage || f == detail::Format::Nifti)
    return f;
  return std::nullopt;
}

bool is_pattern(const std::string& name) { return name.find_first_of("*?[") != std::string::npos; }

// The regular files of `dir` whose names match `pattern` (all when empty), naturally ordered.
std::vector<std::string> list_files(const fs::path& dir, const std::string& pattern,
                                    const std::string& spec) {
  std::error_code ec;
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file(ec) || name.starts_with(".")) continue;
    if (pattern.empty() || fnmatch(pattern.c_str(), name.c_str(), 0) == 0)
      files.push_back(e.path().string());
  }
  if (ec) throw InputError(spec + ": cannot list the folder " + dir.string() + ": " + ec.message());
  std::sort(files.begin(), files.end(), natural_less);
  return files;
}

bool same_geometry(const VolumeHeader& a, const VolumeHeader& b, std::string& what) {
  if (a.dims != b.dims) {
    what = "dimensions " + std::to_string(b.dims[0]) + "x" + std::to_string(b.dims[1]) + "x" +
           std::to_string(b.dims[2]) + " differ from " + std::to_string(a.dims[0]) + "x" +
           std::to_string(a.dims[1]) + "x" + std::to_string(a.dims[2]);
    return false;
  }
  const auto near = [](double x, double y) { return std::abs(x - y) <= 1e-5 * std::max(1.0, std::abs(x)); };
  for (int i = 0; i < 3; ++i)
    if (!near(a.geometry.spacing[i], b.geometry.spacing[i])) {
      what = "spacing " + number_text(b.geometry.spacing[i]) + " along axis " + std::to_string(i) +
             " differs from " + number_text(a.geometry.spacing[i]);
      return false;
    }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::abs(a.geometry.direction(r, c) - b.geometry.direction(r, c)) > 1e-5) {
        what = "orientation (direction of axis " + std::to_string(c) + ") differs";
        return false;
      }
  return true;
}

}  // namespace

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      // Compare the runs as numbers: without leading zeros, the longer is larger.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // "t02" after "t2": a stable order
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

VolumeSeries VolumeSeries::open(const std::string& spec, const LoadOptions& options) {
  VolumeSeries s;
  s.source_ = spec;
  s.options_ = options;
  s.options_.time_step = 0;
  const fs::path path(spec);
  std::error_code ec;
  std::vector<std::string> files;
  if (!options.raw && is_pattern(path.filename().string())) {
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec)) throw InputError(spec + ": folder " + dir.string() + " not found");
    files = list_files(dir, path.filename().string(), spec);
    if (files.empty()) throw InputError(spec + ": no file matches the pattern");
  } else if (!options.raw && fs::is_directory(path, ec)) {
    for (const std::string& f : list_files(path, "", spec))
      if (series_format(f)) files.push_back(f);
    // .nhdr and .mhd name their data files, which list_files found too and the family skips.
  }
  if (files.empty()) {  // one file (or a DICOM folder): its own steps
    if (detail::reads_as_dicom(spec, s.options_)) {
      s.first_ = load_volume(spec, s.options_);
      s.header_ = detail::dicom_header(s.first_);
    } else {
      s.header_ = read_volume_header(spec, s.options_);
    }
    for (std::int64_t t = 0; t < s.header_.time_steps; ++t) s.steps_.push_back({spec, t});
    s.count_ = s.header_.time_steps;
    return s;
  }
  const std::optional<detail::Format> format = series_format(files.front());
  if (!format)
    throw InputError(files.front() + ": not a NRRD, MetaImage or NIfTI file; a series of files "
                                     "holds one of these formats (a DICOM series: give its folder)");
  for (const std::string& f : files) {
    const std::optional<detail::Format> other = series_format(f);
    if (other != format)
      throw InputError(f + ": is " + (other ? detail::format_name(*other) : "not a volume file") +
                       " in a series of " + detail::format_name(*format) + " files (" +
                       files.front() + ")");
    const VolumeHeader h = read_volume_header(f, s.options_);
    if (h.time_steps != 1)
      throw InputError(f + ": holds " + std::to_string(h.time_steps) +
                       " time steps; each file of a series must be one 3-D volume");
    std::string what;
    if (s.steps_.empty())
      s.header_ = h;
    else if (!same_geometry(s.header_, h, what))
      throw InputError(f + ": its " + what + " of " + files.front() +
                       ", the series' first file; every step must share them");
    s.steps_.push_back({f, 0});
  }
  s.count_ = std::int64_t(s.steps_.size());
  s.header_.time_steps = s.count_;
  return s;
}

VolumeSeries VolumeSeries::generated(std::string source, VolumeHeader header, std::int64_t steps,
                                     std::function<Volume(std::int64_t)> make) {
  if (steps < 1) throw InputError(source + ": a series needs at least one step");
  VolumeSeries s;
  s.source_ = std::move(source);
  s.header_ = header;
  s.header_.time_steps = steps;
  s.count_ = steps;
  s.make_ = std::move(make);
  return s;
}

void check_time_step(const VolumeSeries& series, std::int64_t t) {
  detail::check_time_step(series.source(), t, series.steps());
}

std::string VolumeSeries::step_source(std::int64_t t) const {
  check_time_step(*this, t);
  if (make_) return source_ + " step " + std::to_string(t);
  const Step& s = steps_[std::size_t(t)];
  return header_.time_steps > 1 && s.file == source_ ? s.file + " step " + std::to_string(s.index)
                                                     : s.file;
}

Volume VolumeSeries::load(std::int64_t t) const {
  check_time_step(*this, t);
  Volume v;
  if (make_) {
    v = make_(t);
  } else if (t == 0 && !first_.empty()) {
    v = std::move(first_);
    first_ = Volume();
  } else {
    const Step& s = steps_[std::size_t(t)];
    LoadOptions o = options_;
    o.time_step = s.index;
    v = load_volume(s.file, o);
  }
  VolumeHeader got{v.dims(), header_.type, v.geometry()};
  std::string what;
  if (!same_geometry(header_, got, what))
    throw InputError(step_source(t) + ": its " + what + " of the series' first step");
  return v;
}

}  // namespace isocast
