#include "overlay.h"

#include "isocast/fidelity.h"

namespace isocast::cli {

const char* overlay_name(Overlay o) {
  switch (o) {
    case Overlay::Image:
      return "image";
    case Overlay::Classes:
      return "classes";
    case Overlay::Aux:
      return "t";
    case Overlay::Difference:
      return "diff";
  }
  return "?";
}

const char* overlay_label(Overlay o) {
  switch (o) {
    case Overlay::Image:
      return "image";
    case Overlay::Classes:
      return "pixel classes (Fig. 4)";
    case Overlay::Aux:
      return "T, the 1/n image";
    case Overlay::Difference:
      return "difference vs baseline";
  }
  return "?";
}

Image<Rgba8> overlay_image(const Frame& frame, const Frame* baseline, Overlay overlay) {
  switch (overlay) {
    case Overlay::Classes:
      return class_image(frame);
    case Overlay::Aux:
      return frame.aux_depth.empty() ? frame.color : aux_image(frame);
    case Overlay::Difference:
      return difference_image(frame, *baseline);
    case Overlay::Image:
      break;
  }
  return frame.color;
}

}  // namespace isocast::cli
