// Renders a built-in sphere through the installed library; exits 0 when the centre pixel hits.
#include <cstdio>

#include "isocast/builtin.h"
#include "isocast/render.h"

int main() {
  const isocast::BuiltinVolume b = isocast::make_builtin("sphere", 32);
  isocast::CameraParams p;
  p.width = p.height = 33;
  isocast::RenderSettings s;
  s.surfaces = b.surfaces;
  const isocast::Frame f =
      isocast::make_renderer("cpu")->render(b.volume, isocast::make_orbit_camera(b.volume, p), s);
  std::printf("consumer: %llu samples, centre layer %d\n",
              static_cast<unsigned long long>(f.stats.samples()), f.layer.at(16, 16));
  return f.layer.at(16, 16) == 0 ? 0 : 1;
}
