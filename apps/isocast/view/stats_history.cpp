#include "stats_history.h"

namespace isocast::cli {

void StatsHistory::add(double now, const FrameStats& st) {
  frames_.push_back({now, float(st.time_ms), float(st.pass1.time_ms), float(st.pass2.time_ms),
                     float(st.samples()), float(st.n),
                     st.analysis ? float(st.analysis->aux.s) : 0.0f});
  while (frames_.size() > 1 && frames_.front().at < now - seconds_) frames_.pop_front();
}

std::vector<float> StatsHistory::series(float Entry::*field) const {
  std::vector<float> out;
  out.reserve(frames_.size());
  for (const Entry& e : frames_) out.push_back(e.*field);
  return out;
}

}  // namespace isocast::cli
