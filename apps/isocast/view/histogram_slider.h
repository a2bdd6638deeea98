// A slider over the volume's value range with its histogram drawn behind it, so an isovalue
// can be put between the populations it separates.
#pragma once

#include "isocast/histogram.h"

namespace isocast::cli {

// Returns true when the user moved `value`. Bar heights are log(1 + count), so the small
// populations (bone in a CT) still show next to the background's peak.
bool histogram_slider(const char* label, double& value, const Histogram& histogram);

}  // namespace isocast::cli
