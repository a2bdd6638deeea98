// The --raw-* and --memory-limit options of the CLI and their translation into LoadOptions.
#include "volume_options.h"

#include <algorithm>
#include <cstdint>

#include "isocast/error.h"
#include "option_checks.h"

namespace isocast::cli {

namespace {

constexpr ScalarType kTypes[] = {ScalarType::UInt8,   ScalarType::Int8,   ScalarType::UInt16,
                                 ScalarType::Int16,   ScalarType::UInt32, ScalarType::Int32,
                                 ScalarType::Float32, ScalarType::Float64};

std::vector<std::string> type_names() {
  std::vector<std::string> names;
  for (ScalarType t : kTypes) names.emplace_back(scalar_name(t));
  return names;
}

}  // namespace

void add_volume_options(CLI::App& app, VolumeOptions& options) {
  app.add_option("--memory-limit", options.memory_limit,
                 "refuse volumes needing more memory than this (e.g. 512M, 8G, none; default: "
                 "this machine's memory)");
  non_negative_integer(app.add_option("--time", options.time_step,
                                      "the time step to open, from 0, of a 4-D file, a series of "
                                      "files ('phase_*.nrrd', a folder) or a moving built-in"))
      ->capture_default_str();
  integer_in(app.add_option("--builtin-steps", options.builtin_steps,
                            "time steps a moving built-in (metaballs, balloon) is cut into"),
             1, 100000)
      ->capture_default_str();
  CLI::Option* dims = positive_integer(app.add_option("--raw-dims", options.raw_dims,
                                                      "read FILE as headerless raw voxels of "
                                                      "these dimensions (X,Y,Z; x fastest)"))
                          ->delimiter(',')
                          ->expected(3)
                          ->group("Raw volumes");
  app.add_option("--raw-type", options.raw_type, "raw scalar type")
      ->check(CLI::IsMember(type_names()))
      ->capture_default_str()
      ->needs(dims)
      ->group("Raw volumes");
  app.add_option("--raw-endian", options.raw_endian, "raw byte order")
      ->check(CLI::IsMember({"little", "big"}))
      ->capture_default_str()
      ->needs(dims)
      ->group("Raw volumes");
  non_negative_integer(
      app.add_option("--raw-skip", options.raw_skip, "bytes to skip before the raw voxels"))
      ->capture_default_str()
      ->needs(dims)
      ->group("Raw volumes");
  positive_number(
      app.add_option("--raw-spacing", options.raw_spacing, "raw voxel spacing in mm (x,y,z)"))
      ->delimiter(',')
      ->expected(3)
      ->needs(dims)
      ->group("Raw volumes");
}

void add_volume_argument(CLI::App& app, std::string& spec, std::string& positional,
                         const std::string& help) {
  app.add_option("volume", positional, help + " (or give it as --volume)");
  app.add_option("--volume", spec, help)->capture_default_str();
}

void take_volume_argument(const CLI::App& app, std::string& spec, const std::string& positional) {
  if (app.count("volume") == 0) return;
  if (app.count("--volume") > 0 && spec != positional)
    throw InputError("two volumes given: '" + positional + "' and --volume '" + spec +
                     "'; give one");
  spec = positional;
}

// "4G", "512M", "1000000", "none": bytes, with a binary suffix.
std::size_t parse_memory_limit(const std::string& text) {
  if (text.empty()) return 0;  // LoadOptions' default: the machine's memory
  if (text == "none") return SIZE_MAX;
  std::size_t digits = 0;
  while (digits < text.size() && text[digits] >= '0' && text[digits] <= '9') ++digits;
  const std::string suffix = text.substr(digits);
  int shift = -1;
  if (suffix.empty() || suffix == "B") shift = 0;
  if (suffix == "K" || suffix == "KiB") shift = 10;
  if (suffix == "M" || suffix == "MiB") shift = 20;
  if (suffix == "G" || suffix == "GiB") shift = 30;
  if (suffix == "T" || suffix == "TiB") shift = 40;
  if (digits == 0 || digits > 15 || shift < 0)
    throw InputError("--memory-limit '" + text + "' is not a size (e.g. 512M, 8G, or none)");
  const std::size_t value = std::stoull(text.substr(0, digits));
  if (value == 0 || value > (SIZE_MAX >> shift))
    throw InputError("--memory-limit '" + text + "' is out of range");
  return value << shift;
}

LoadOptions to_load_options(const VolumeOptions& options) {
  LoadOptions load;
  load.memory_limit = parse_memory_limit(options.memory_limit);
  load.time_step = options.time_step;
  if (options.raw_dims.empty()) return load;
  if (options.raw_dims.size() != 3 || options.raw_spacing.size() != 3)
    throw InputError("--raw-dims and --raw-spacing take three comma-separated values");
  RawOptions raw;
  raw.dims = {options.raw_dims[0], options.raw_dims[1], options.raw_dims[2]};
  const std::vector<std::string> names = type_names();
  const auto it = std::find(names.begin(), names.end(), options.raw_type);
  if (it == names.end())
    throw InputError("--raw-type: unknown scalar type '" + options.raw_type + "'");
  raw.type = kTypes[it - names.begin()];
  if (options.raw_endian != "little" && options.raw_endian != "big")
    throw InputError("--raw-endian must be little or big, not '" + options.raw_endian + "'");
  raw.big_endian = options.raw_endian == "big";
  raw.header_bytes = options.raw_skip;
  raw.spacing = {options.raw_spacing[0], options.raw_spacing[1], options.raw_spacing[2]};
  load.raw = raw;
  return load;
}

}  // namespace isocast::cli
