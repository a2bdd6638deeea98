// Renders what the viewer's state asks for with one of the library's renderers: a fixed n, or
// the adaptive controller for n auto (AdaptiveRenderer, which carries n from frame to frame),
// and the baseline of the same view when the difference overlay needs it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "isocast/adaptive.h"
#include "isocast/fidelity.h"
#include "isocast/view.h"
#include "overlay.h"

namespace isocast::cli {

struct ViewFrame {
  Frame frame;
  std::optional<Frame> baseline;  // rendered for the difference overlay (frame.stats.comparison)
  Image<Rgba8> picture;           // what the window shows
};

class ViewRenderer {
 public:
  // `backend` as `--backend` (make_renderer); note() says which backend renders and why.
  explicit ViewRenderer(const std::string& backend);
  // Throws InputError for what cannot be rendered (e.g. more surfaces than a backend takes).
  ViewFrame render(const Volume& volume, const SavedView& view, Overlay overlay);
  const std::string& note() const { return note_; }
  // The volume a coming frame will show (Renderer::prefetch).
  void prefetch(const Volume& next) { renderer_->prefetch(next); }

 private:
  std::string note_;  // first: make_renderer writes it while renderer_ is made
  std::unique_ptr<Renderer> renderer_;
  AdaptiveRenderer adaptive_;
};

}  // namespace isocast::cli
