// `isocast view`: the interactive viewer (apps/isocast/view/). Built when ISOCAST_WITH_VIEWER
// is on; without it the command still parses and says how to get it.
#include "commands.h"
#include "isocast/error.h"
#include "option_checks.h"
#include "view/viewer.h"

namespace isocast::cli {

Action add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewerOptions>();
  CLI::App* c = app.add_subcommand(
      "view",
      "Interactive viewer: orbit, edit isosurfaces, switch methods, see the two-pass classes "
      "and timings live. Mouse: drag to orbit, scroll to zoom. Keys: R reset the view, 1-6 the "
      "anatomical presets, H hide the panels, Esc quit");
  c->add_option("volume", o->volume_spec,
                "Volume file (NRRD, MetaImage, NIfTI, DICOM, raw) or builtin:NAME "
                "(default: the view file's volume, else builtin:torus)");
  integer_in(c->add_option("--builtin-size", o->builtin_size,
                           "Voxels per axis of a built-in volume (128)"),
             8, 1024);
  add_volume_options(*c, o->volume);
  c->add_option("--iso", o->iso,
                "Isosurface VALUE[:RRGGBB[:OPACITY]], repeatable; default: the view file's, "
                "the built-in's own or a suggested value")
      ->allow_extra_args(false);
  c->add_option("--view-file", o->view_file,
                "Start from a saved view (JSON, as `isocast render --view-file` reads); the "
                "options given here replace its values");
  c->add_option("--size", o->size, "Window size WxH (default: the view file's, else 960x640)");
  c->add_option("--skip", o->skip,
                "Empty-space skipping: minmax or none (default: the view file's, else minmax)")
      ->check(CLI::IsMember({"minmax", "none"}));
  c->add_option("--intersect", o->intersect,
                "exact (the true surface of the trilinear field) or sampled (the lattice of "
                "half-voxel steps); default: the view file's, else exact")
      ->check(CLI::IsMember({"exact", "sampled"}));
  c->add_option("--certify", o->certify,
                "Certified two-pass: on or off (default: the view file's, else on)")
      ->check(CLI::IsMember({"on", "off"}));
  c->add_option("--backend", o->backend, "Rendering backend (auto: gl when a context can be made)")
      ->check(CLI::IsMember({"cpu", "gl", "auto"}))
      ->capture_default_str();
  c->add_option("--script", o->script,
                "Steps to run, one a frame, separated by ';': frames=N (render N frames), "
                "orbit=DAZ,DEL (turn, degrees), zoom=F (multiply), method=baseline|twopass, "
                "skip=minmax|none, certify=on|off, "
                "n=N|auto, overlay=image|classes|t|diff, screenshot=FILE.png (the frame, without "
                "the panels), save-view=FILE.json, load-view=FILE.json, quit. E.g. "
                "\"orbit=30,10;frames=3;screenshot=a.png;quit\"");
  return [o]() -> int {
#ifdef ISOCAST_HAS_VIEWER
    return run_viewer(*o);
#else
    (void)o;
    throw InputError(
        "this isocast was built without the viewer (ISOCAST_WITH_VIEWER=OFF; it needs Debian's "
        "libglfw3-dev and libimgui-dev); render headless with `isocast render`");
#endif
  };
}

}  // namespace isocast::cli
