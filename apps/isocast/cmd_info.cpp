// `isocast info VOLUME`: what a volume holds (geometry, memory, value statistics, a histogram) and
// isovalues to start from, as text or JSON.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "isocast/histogram.h"
#include "isocast/io.h"
#include "isocast/series.h"
#include "isocast/builtin.h"
#include "option_checks.h"
#include "stderr_progress.h"
#include "volume_options.h"
#include "volume_source.h"

namespace isocast::cli {

namespace {

constexpr int kBins = 256;
constexpr int kRows = 32;  // text histogram rows, kBins / kRows bins each
constexpr int kBarWidth = 50;
const std::vector<double> kPercentiles = {1, 5, 25, 50, 75, 95, 99};

// One time step of a series: where it comes from and its values' range.
struct StepRange {
  std::string source;
  ValueRange range;
};

struct Info {
  Volume volume;
  std::int64_t time_step = 0;
  double time_spacing = 0;
  std::vector<StepRange> steps;  // every step of a series; empty for a single volume
  Histogram histogram;              // its min and max are the range of the finite values
  std::vector<double> percentiles;  // of kPercentiles, exact; empty without finite values
  std::vector<double> isovalues;
  Vec3 size_mm, lo, hi;
};

Info describe(Volume volume) {
  Info info;
  info.histogram = compute_histogram(volume, kBins);
  info.percentiles = exact_percentiles(volume, kPercentiles);
  info.isovalues = suggest_isovalues(info.histogram);
  const Dims& d = volume.dims();
  info.size_mm =
      hadamard(volume.geometry().spacing, Vec3{double(d[0]), double(d[1]), double(d[2])});
  volume.world_bounds(info.lo, info.hi);
  info.volume = std::move(volume);
  return info;
}

nlohmann::json to_json(const Vec3& v) {
  return {v.x, v.y, v.z};
}

bool is_integer(ScalarType type) {
  return type != ScalarType::Float32 && type != ScalarType::Float64;
}

// A voxel value as the data stores it: integers whole, floats in the shortest form that reads
// back as the same value of the stored type.
std::string format_value(double v, ScalarType type) {
  char buf[64];
  std::to_chars_result r;
  if (type == ScalarType::Float32)
    r = std::to_chars(buf, buf + sizeof buf, float(v));
  else if (type == ScalarType::Float64)
    r = std::to_chars(buf, buf + sizeof buf, v);
  else
    r = std::to_chars(buf, buf + sizeof buf, std::int64_t(v));
  return std::string(buf, r.ptr);
}

nlohmann::json value_json(double v, ScalarType type) {
  return is_integer(type) ? nlohmann::json(std::int64_t(v)) : nlohmann::json(v);
}

void print_json(const std::string& file, const Info& info) {
  const Volume& v = info.volume;
  const Geometry& g = v.geometry();
  nlohmann::json j;
  j["file"] = file;
  j["dims"] = {v.dims()[0], v.dims()[1], v.dims()[2]};
  j["voxels"] = v.voxel_count();
  j["type"] = scalar_name(v.type());
  j["spacing_mm"] = to_json(g.spacing);
  j["origin_mm"] = to_json(g.origin);
  j["direction"] = {{"i", to_json(g.direction.column(0))},
                    {"j", to_json(g.direction.column(1))},
                    {"k", to_json(g.direction.column(2))}};
  j["size_mm"] = to_json(info.size_mm);
  j["bounds_mm"] = {{"min", to_json(info.lo)}, {"max", to_json(info.hi)}};
  j["memory_bytes"] = v.byte_size();
  j["range"] = {{"min", value_json(info.histogram.min, v.type())},
                {"max", value_json(info.histogram.max, v.type())}};
  j["percentiles"] = nlohmann::json::object();
  for (std::size_t i = 0; i < info.percentiles.size(); ++i)
    j["percentiles"][std::to_string(int(kPercentiles[i]))] =
        value_json(info.percentiles[i], v.type());
  j["histogram"] = {
      {"min", info.histogram.min}, {"max", info.histogram.max}, {"counts", info.histogram.counts}};
  j["suggested_isovalues"] = info.isovalues;
  if (!v.metadata.empty()) j["metadata"] = v.metadata;  // e.g. "dicom.series_uid"
  if (!info.steps.empty()) {
    j["time_steps"] = info.steps.size();
    j["time_step"] = info.time_step;  // the step the fields above describe
    if (info.time_spacing > 0) j["time_spacing"] = info.time_spacing;
    j["steps"] = nlohmann::json::array();
    for (const StepRange& st : info.steps)
      j["steps"].push_back({{"source", st.source},
                            {"min", value_json(st.range.min, v.type())},
                            {"max", value_json(st.range.max, v.type())}});
  }
  std::printf("%s\n", j.dump(2).c_str());
}

void print_histogram(const Histogram& h) {
  const int per_row = int(h.counts.size()) / kRows;
  std::uint64_t rows[kRows] = {};
  for (std::size_t i = 0; i < h.counts.size(); ++i)
    rows[std::min(int(i) / per_row, kRows - 1)] += h.counts[i];
  // Bars are scaled to the tallest row but the first, when that one (background) towers over
  // the rest; its bar is then cut short and marked '>'.
  const std::uint64_t rest = *std::max_element(rows + 1, rows + kRows);
  const std::uint64_t scale = rest > 0 && rows[0] > 2 * rest ? rest : std::max(rows[0], rest);
  std::printf("histogram   %d rows of %d bins (value from .. to, voxels)\n", kRows, per_row);
  for (int r = 0; r < kRows; ++r) {
    const double from = h.min + r * per_row * h.bin_width();
    const double to = h.min + (r + 1) * per_row * h.bin_width();
    const int len = scale ? int(std::min<std::uint64_t>(rows[r], scale) * kBarWidth / scale) : 0;
    std::printf("  %11.4g .. %-11.4g |%s%s %llu\n", from, to,
                std::string(std::size_t(len), '#').c_str(), rows[r] > scale ? ">" : "",
                static_cast<unsigned long long>(rows[r]));
  }
}

// What a DICOM series says about itself, from Volume::metadata ("dicom.*" keys).
void print_metadata(const Volume& v) {
  const auto get = [&](const char* key) {
    const auto it = v.metadata.find(key);
    return it == v.metadata.end() ? std::string() : it->second;
  };
  if (get("dicom.series_uid").empty() && get("dicom.modality").empty()) return;
  std::string series = get("dicom.series_uid");
  if (!get("dicom.series_description").empty())
    series += " '" + get("dicom.series_description") + "'";
  std::printf("series      %s\n", series.c_str());
  std::printf("modality    %s\n", get("dicom.modality").c_str());
  std::printf("dicom       %s files, %s, stored %s%s%s\n", get("dicom.files").c_str(),
              get("dicom.transfer_syntax").c_str(), get("dicom.stored_type").c_str(),
              get("dicom.rescale").empty() ? "" : ", rescaled: ", get("dicom.rescale").c_str());
  if (!get("dicom.slice_thickness_mm").empty())
    std::printf("thickness   %s mm (slice thickness; the spacing is the slice distance)\n",
                get("dicom.slice_thickness_mm").c_str());
}

void print_text(const std::string& file, const Info& info) {
  const Volume& v = info.volume;
  const Geometry& g = v.geometry();
  const Dims& d = v.dims();
  auto vec = [](Vec3 a) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", a.x, a.y, a.z);
    return std::string(buf);
  };
  std::printf("file        %s\n", file.c_str());
  print_metadata(v);
  std::printf("dimensions  %lld x %lld x %lld (%zu voxels)\n", static_cast<long long>(d[0]),
              static_cast<long long>(d[1]), static_cast<long long>(d[2]), v.voxel_count());
  std::printf("type        %s\n", scalar_name(v.type()));
  std::printf("spacing     %g x %g x %g mm\n", g.spacing.x, g.spacing.y, g.spacing.z);
  std::printf("origin      %s mm (RAS, voxel 0,0,0)\n", vec(g.origin).c_str());
  std::printf("direction   i %s  j %s  k %s\n", vec(g.direction.column(0)).c_str(),
              vec(g.direction.column(1)).c_str(), vec(g.direction.column(2)).c_str());
  std::printf("size        %g x %g x %g mm\n", info.size_mm.x, info.size_mm.y, info.size_mm.z);
  std::printf("bounds      %s .. %s mm (voxel centres)\n", vec(info.lo).c_str(),
              vec(info.hi).c_str());
  std::printf("memory      %zu bytes (%.1f MiB)\n", v.byte_size(),
              double(v.byte_size()) / (1 << 20));
  std::printf("range       %s .. %s\n", format_value(info.histogram.min, v.type()).c_str(),
              format_value(info.histogram.max, v.type()).c_str());
  std::printf("percentiles");  // nearest rank: the smallest value with p% of the voxels <= it
  for (std::size_t i = 0; i < info.percentiles.size(); ++i)
    std::printf("  %g%%: %s", kPercentiles[i], format_value(info.percentiles[i], v.type()).c_str());
  std::printf("%s\n", info.percentiles.empty() ? "  (none: no finite value)" : "");
  print_histogram(info.histogram);
  std::printf("suggested isovalues");
  for (double iso : info.isovalues) std::printf("  %g", iso);
  std::printf("%s\n", info.isovalues.empty() ? "  (none: the volume has a single value)" : "");
  if (info.steps.empty()) return;
  std::printf("time steps  %zu", info.steps.size());
  if (info.time_spacing > 0) std::printf(", %g apart (the file's time unit)", info.time_spacing);
  std::printf("; the above is step %lld\n", static_cast<long long>(info.time_step));
  for (std::size_t t = 0; t < info.steps.size(); ++t)
    std::printf("  step %-4zu range %s .. %s  %s\n", t,
                format_value(info.steps[t].range.min, v.type()).c_str(),
                format_value(info.steps[t].range.max, v.type()).c_str(),
                info.steps[t].source.c_str());
}

// Every step's range, read a step at a time through the stream (at most two steps held);
// step `shown`, already read, is not asked for (read ahead, it may be read once more).
std::vector<StepRange> step_ranges(const VolumeSeries& series, const LoadOptions& load,
                                   std::int64_t shown, const Volume& shown_volume,
                                   Progress& progress) {
  std::vector<StepRange> out;
  StreamOptions so;
  so.memory_limit = load.memory_limit;
  so.read_ahead = 1;
  StepStream stream(series, so);
  for (std::int64_t t = 0; t < series.steps(); ++t) {
    progress.note("range of step " + std::to_string(t + 1) + "/" + std::to_string(series.steps()));
    out.push_back({series.step_source(t),
                   t == shown ? shown_volume.range() : stream.get(t).volume.range()});
  }
  return out;
}

}  // namespace

Action add_info_command(CLI::App& app) {
  struct State {
    std::string file;
    VolumeOptions volume;
    int builtin_size = 128;
    bool json = false;
  };
  auto state = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Describe a volume: geometry, value range, histogram and suggested isovalues");
  cmd->add_option("file", state->file,
                  "volume file (.nrrd .nhdr .mha .mhd .nii .nii.gz .dcm, or raw), a DICOM folder, "
                  "a series of files: a pattern ('phase_*.nrrd') or a folder of them, or "
                  "builtin:NAME")
      ->required();
  integer_in(cmd->add_option("--builtin-size", state->builtin_size,
                             "Voxels per axis of a built-in volume"),
             8, kMaxBuiltinSize)
      ->capture_default_str();
  add_volume_options(*cmd, state->volume);
  cmd->add_flag("--json", state->json, "print JSON instead of text");
  return [state] {
    // Reading, then the statistics (histogram, exact percentiles): each can take seconds.
    Progress progress("info", 2, 0, stderr_progress(Progress::Output::Off));
    progress.note("reading " + state->file);
    LoadOptions load = to_load_options(state->volume);
    load.progress = progress.files("reading " + state->file);
    const VolumeSeries series =
        open_series(state->file, load, state->builtin_size, state->volume.builtin_steps);
    check_time_step(series, load.time_step);
    Volume volume = series.load(load.time_step);
    progress.advance(0, "histogram and percentiles");
    Info info = describe(std::move(volume));
    info.time_step = load.time_step;
    info.time_spacing = series.header().time_spacing;
    if (series.steps() > 1)
      info.steps = step_ranges(series, load, load.time_step, info.volume, progress);
    progress.clear();
    if (state->json)
      print_json(state->file, info);
    else
      print_text(state->file, info);
    return 0;
  };
}

}  // namespace isocast::cli
