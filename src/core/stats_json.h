// FrameStats as a JSON value, for the library's writers that nest it (sequences, the bench).
#pragma once

#include <nlohmann/json.hpp>

#include "isocast/stats.h"

namespace isocast {

nlohmann::ordered_json stats_json(const FrameStats& stats);
nlohmann::ordered_json fidelity_json(const Fidelity& fidelity);

}  // namespace isocast
