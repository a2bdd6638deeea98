// What the window shows of a frame: the image, or one of the two-pass diagnostics drawn by the
// library's own helpers (include/isocast/fidelity.h), as `isocast render --classes/--aux/--diff`.
#pragma once

#include "isocast/image.h"
#include "isocast/render.h"

namespace isocast::cli {

enum class Overlay { Image, Classes, Aux, Difference };
inline constexpr Overlay kOverlays[] = {Overlay::Image, Overlay::Classes, Overlay::Aux,
                                        Overlay::Difference};
const char* overlay_name(Overlay o);   // image, classes, t, diff (the --script values)
const char* overlay_label(Overlay o);  // for the panel

// The picture for `overlay`: the colour image; the pixel classes (the paper's Fig. 4); T (at
// its own 1/n size); the difference against `baseline` (Fig. 6), which must then be given.
// A two-pass diagnostic of a baseline frame is its colour image.
Image<Rgba8> overlay_image(const Frame& frame, const Frame* baseline, Overlay overlay);

}  // namespace isocast::cli
