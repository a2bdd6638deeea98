// Opens what `--volume` names: a file through the readers, or `builtin:NAME`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "isocast/camera.h"
#include "isocast/histogram.h"
#include "isocast/io.h"
#include "isocast/render.h"
#include "isocast/series.h"

namespace isocast::cli {

struct OpenedVolume {
  VolumeSeries series;  // every time step of what the spec names (one for a 3-D file)
  Volume volume;        // the step LoadOptions::time_step
  std::vector<Surface> builtin_surfaces;  // a built-in's own
  // Of its voxels, made on first use: a render whose isovalue is given needs none.
  const Histogram& histogram() const;
  // The built-in's surfaces; for a file, one suggested from the histogram.
  std::vector<Surface> default_surfaces() const;

 private:
  mutable std::optional<Histogram> histogram_;
};

// The NAME of a `builtin:NAME` spec; nothing for a file.
std::optional<std::string> builtin_name(const std::string& spec);

// `spec`: a file, a pattern or folder of files (VolumeSeries::open), or builtin:NAME (a moving
// one cut into `builtin_steps` steps); reads no step.
VolumeSeries open_series(const std::string& spec, const LoadOptions& options, int builtin_size,
                         int builtin_steps = kDefaultBuiltinSteps);
// open_series(), then the step options.time_step.
OpenedVolume open_volume(const std::string& spec, const LoadOptions& options, int builtin_size,
                         int builtin_steps = kDefaultBuiltinSteps);

// Warns on stderr for each surface whose isovalue no voxel value crosses (at or beyond the
// volume's range), naming the value and the range: such a surface is empty, and an empty image
// would otherwise pass in silence. Not an error: the exit status stays 0.
void warn_empty_surfaces(const Volume& volume, const std::vector<Surface>& surfaces);

// --step against the volume (resolve_step), as an InputError that names the option.
void check_step(const Volume& volume, const RenderSettings& settings);

// make_renderer() for `--backend NAME`; its errors name the option. `why` as make_renderer's.
std::unique_ptr<Renderer> open_renderer(const std::string& backend, const RendererOptions& options,
                                        std::string* why = nullptr);

// A finite number, the whole text; InputError "what: 'text' is not a number" otherwise.
double parse_number(const std::string& text, const std::string& what);
// "VALUE[:RRGGBB[:OPACITY]]", e.g. "-400:e8c4a8:0.3". Throws InputError naming the bad part.
Surface parse_surface(const std::string& text);
// --view PRESET then --azimuth/--elevation: the preset's angles plus the ones given.
void apply_view(CameraParams& camera, const std::string& preset);
// --n: an integer in 1..64, or "auto" (returned as 0).
int parse_n(const std::string& text);
// "WxH", or "N" for N x N.
void parse_size(const std::string& text, int& width, int& height);
// Writes an output file (stats, CSV, JSON); InputError naming the path when it cannot.
void write_text(const std::string& path, const std::string& text);
// "RRGGBB" (opaque).
Rgba parse_rgb(const std::string& text, const std::string& what);

}  // namespace isocast::cli
