#include "sheet.h"

#include "isocast/fidelity.h"

namespace isocast::bench {

Image<Rgba8> image_sheet(Renderer& renderer, const Volume& volume, const Camera& camera,
                         const RenderSettings& settings, const std::vector<int>& ns) {
  // The paper's method (sampled) at each n against the sampled plain baseline: what
  // certification (the default, whose difference images would all be black) saves.
  RenderSettings s = settings;
  s.intersect = Intersect::Sampled;
  s.method = Method::Baseline;
  s.skip = SkipMode::None;
  s.certify = false;
  const Frame base = renderer.render(volume, camera, s);
  s.method = Method::TwoPass;
  std::vector<Image<Rgba8>> tiles(2);
  for (std::size_t i = 0; i < ns.size(); ++i) {
    s.n = ns[i];
    const Frame f = renderer.render(volume, camera, s);
    if (i == ns.size() / 2) {
      tiles[0] = f.color;
      tiles[1] = class_image(f);
    }
    tiles.push_back(difference_image(f, base));
  }
  constexpr int kGap = 4;
  const int w = camera.width, h = camera.height;
  Image<Rgba8> sheet(int(tiles.size()) * (w + kGap) - kGap, h, Rgba8{64, 64, 64, 255});
  for (std::size_t t = 0; t < tiles.size(); ++t)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) sheet.at(int(t) * (w + kGap) + x, y) = tiles[t].at(x, y);
  return sheet;
}

}  // namespace isocast::bench
