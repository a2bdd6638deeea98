#include "method_options.h"

#include "isocast/error.h"
#include "volume_source.h"

namespace isocast::cli {

void add_method_options(CLI::App& app, MethodOptions& o) {
  app.add_option("--intersect", o.intersect,
                 "How rays find the surface: exact (the true isosurface of the trilinear field, "
                 "solved per voxel cell) or sampled (samples every --step mm, refined by "
                 "--refine bisections, as the paper; may step over thin structures)")
      ->check(CLI::IsMember({"exact", "sampled"}))
      ->capture_default_str();
  app.add_option("--skip", o.skip,
                 "Empty-space skipping: minmax (the volume's min-max pyramid; the same image) "
                 "or none (every sample)")
      ->check(CLI::IsMember({"minmax", "none"}))
      ->capture_default_str();
  app.add_option("--skip-voxels", o.skip_voxels,
                 "Inside an active cell, also skip the voxel cells whose 8 voxels cannot hold "
                 "a crossing: on or off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--skip-cells", o.skip_cells,
                 "The pyramid's cell sides in voxel cells, finest first, e.g. 4,32 (powers of "
                 "two, at most 4 levels)");
  app.add_option("--certify", o.certify,
                 "Two-pass: on starts each pixel where the pyramid proves its cell's rays empty "
                 "(the baseline's image, bit for bit); off trusts T as the paper does (faster "
                 "at large n, may lose thin structures)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
}

void apply_method_options(const MethodOptions& o, RenderSettings& s) {
  s.intersect = *parse_intersect(o.intersect);  // CLI11 checked the names
  s.skip = *parse_skip_mode(o.skip);
  s.skip_voxels = o.skip_voxels == "on";
  s.certify = o.certify == "on";
  if (o.skip_cells.empty()) return;
  s.skip_cells.clear();
  std::size_t p = 0;
  while (p <= o.skip_cells.size()) {
    const std::size_t q = std::min(o.skip_cells.find(',', p), o.skip_cells.size());
    const double v = parse_number(o.skip_cells.substr(p, q - p), "--skip-cells");
    if (v != int(v)) throw InputError("--skip-cells '" + o.skip_cells + "': give whole numbers");
    s.skip_cells.push_back(int(v));
    p = q + 1;
  }
}

}  // namespace isocast::cli
