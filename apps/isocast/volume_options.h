// Command-line options that say how to load a volume (--raw-* for headerless files), shared by
// the subcommands that take a volume file.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "isocast/io.h"

namespace isocast::cli {

struct VolumeOptions {
  std::vector<std::int64_t> raw_dims;  // empty: the file has a header
  std::string raw_type = "uint8";      // a scalar_name(): uint8, int16, float32, ...
  std::string raw_endian = "little";
  std::size_t raw_skip = 0;  // header bytes before the voxels
  std::vector<double> raw_spacing{1, 1, 1};
  std::string memory_limit;  // "" : the machine's memory; "none", or bytes with K/M/G/T suffix
  std::int64_t time_step = 0;  // --time: the step of a series to open
  int builtin_steps = 20;      // --builtin-steps: a moving built-in's steps (kDefaultBuiltinSteps)
};

// Adds --raw-dims X,Y,Z, --raw-type T, --raw-endian little|big, --raw-skip B and
// --raw-spacing x,y,z, --memory-limit SIZE, --time K and --builtin-steps N to `app`, writing into `options` (which must outlive
// the parse). CLI11 rejects malformed values and --raw-* options without --raw-dims.
void add_volume_options(CLI::App& app, VolumeOptions& options);

// The volume as a positional argument beside --volume (`isocast render scan.nii.gz`, as `view`
// and `info` take it): adds both to `app`, --volume into `spec` (which holds the default), the
// positional into `positional`; take_volume_argument() after the parse picks the one given.
void add_volume_argument(CLI::App& app, std::string& spec, std::string& positional,
                         const std::string& help);
// `spec` = the positional volume when one was given; InputError when --volume names another.
void take_volume_argument(const CLI::App& app, std::string& spec, const std::string& positional);

// The LoadOptions they mean; throws InputError for values CLI11 could not check.
LoadOptions to_load_options(const VolumeOptions& options);

}  // namespace isocast::cli
