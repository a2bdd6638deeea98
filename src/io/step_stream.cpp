// StepStream: one reading thread fills a cache of steps ahead of the one being drawn, within a
// byte limit that counts a step from the moment its read starts.
#include <algorithm>
#include <chrono>

#include "core/voxel_pool.h"
#include "io/file_util.h"
#include "isocast/error.h"
#include "isocast/series.h"

namespace isocast {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Reads step t and prepares it; errors are kept for get() to throw.
void read_step(const VolumeSeries& series, const StreamOptions& options, std::int64_t t,
               StreamedStep& out, std::exception_ptr& error) {
  try {
    const auto t0 = Clock::now();
    out.step = t;
    out.volume = series.load(t);
    out.read_ms = ms_since(t0);
    const auto t1 = Clock::now();
    if (options.prepare) options.prepare(out.volume);
    out.prepare_ms = ms_since(t1);
  } catch (...) {
    error = std::current_exception();
  }
}

}  // namespace

StepStream::StepStream(const VolumeSeries& series, StreamOptions options)
    : series_(series), options_(std::move(options)) {
  stats_.limit_bytes =
      options_.memory_limit != 0 ? options_.memory_limit : default_memory_limit();
  stats_.step_bytes = series_.header().step_bytes();
  if (stats_.step_bytes > stats_.limit_bytes)
    throw InputError(series_.source() + ": a step's voxels need " +
                     detail::size_text(stats_.step_bytes) + ", over the memory limit of " +
                     detail::size_text(stats_.limit_bytes) +
                     (options_.memory_limit != 0 ? " (--memory-limit)" : " (this machine's memory)"));
  options_.read_ahead = std::max(0, options_.read_ahead);
  keep_all_ = options_.loop &&
              std::size_t(series_.steps()) <= stats_.limit_bytes / stats_.step_bytes;
  pool_ = std::make_shared<VoxelPool>(stats_.step_bytes, 0);
  fit_pool();
  reader_ = std::thread([this] { run(); });
}

StepStream::~StepStream() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  reader_.join();
}

std::vector<std::int64_t> StepStream::wanted_after(std::int64_t t) const {
  std::vector<std::int64_t> w{t};
  const std::int64_t n = series_.steps();
  for (int k = 1; k <= options_.read_ahead && k < n; ++k) {
    const std::int64_t next = t + k;
    if (next < n)
      w.push_back(next);
    else if (options_.loop)
      w.push_back(next % n);
  }
  return w;
}

std::size_t StepStream::kept_bytes() const { return pool_->kept() * stats_.step_bytes; }

void StepStream::fit_pool(std::size_t extra) {
  const std::size_t used = stats_.held_bytes + extra;
  const std::size_t room =
      stats_.limit_bytes > used ? (stats_.limit_bytes - used) / stats_.step_bytes : 0;
  pool_->set_keep(std::min<std::size_t>(room, 2));
}

bool StepStream::make_room(std::int64_t next) {
  const auto rank = [&](std::int64_t t) {  // place in the wanted order; not wanted: last
    return std::size_t(std::find(wanted_.begin(), wanted_.end(), t) - wanted_.begin());
  };
  fit_pool(stats_.step_bytes);  // a kept buffer goes before a step does
  while (stats_.held_bytes + stats_.step_bytes > stats_.limit_bytes) {
    // A ready step wanted after `next` or not at all: the one wanted last, or if none is
    // wanted, the least recently used (a read in flight is never evicted).
    auto victim = entries_.end();
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (!it->second.ready || rank(it->first) <= rank(next)) continue;
      if (victim == entries_.end() || rank(it->first) > rank(victim->first) ||
          (rank(it->first) == rank(victim->first) && it->second.used < victim->second.used))
        victim = it;
    }
    if (victim == entries_.end()) return false;
    entries_.erase(victim);
    stats_.held_bytes -= stats_.step_bytes;
    ++stats_.evictions;
  }
  return true;
}

void StepStream::run() {
  const VoxelPool::Use use(pool_);  // this thread's reads take the dropped steps' buffers
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    // The first wanted step not in the cache, if there is room for it.
    std::int64_t next = -1;
    changed_.wait(lock, [&] {
      if (stop_) return true;
      next = -1;
      for (std::int64_t t : wanted_)
        if (!entries_.count(t)) {
          next = t;
          break;
        }
      return next >= 0 && make_room(next);
    });
    if (stop_) return;
    entries_[next].used = ++clock_;  // reserved: its bytes count from now
    stats_.held_bytes += stats_.step_bytes;
    fit_pool();
    stats_.peak_bytes = std::max(stats_.peak_bytes, stats_.held_bytes + kept_bytes());
    stats_.peak_steps = std::max(stats_.peak_steps, int(entries_.size()));
    ++stats_.reads;
    lock.unlock();
    StreamedStep step;
    std::exception_ptr error;
    read_step(series_, options_, next, step, error);
    lock.lock();
    Entry& e = entries_[next];
    e.step = std::move(step);
    e.error = error;
    e.ready = true;
    changed_.notify_all();
  }
}

StreamedStep StepStream::get(std::int64_t t) {
  check_time_step(series_, t);
  const auto t0 = Clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  const auto it = entries_.find(t);
  const bool ahead = it != entries_.end() && it->second.ready;
  if (ahead) ++stats_.hits;
  wanted_ = wanted_after(t);
  for (std::int64_t w : wanted_)
    if (auto e = entries_.find(w); e != entries_.end()) e->second.used = ++clock_;
  if (!keep_all_) {  // steps no longer wanted go, their buffers to the pool once drawn
    for (auto e = entries_.begin(); e != entries_.end();) {
      if (e->second.ready && std::find(wanted_.begin(), wanted_.end(), e->first) == wanted_.end()) {
        e = entries_.erase(e);
        stats_.held_bytes -= stats_.step_bytes;
        ++stats_.evictions;
      } else {
        ++e;
      }
    }
    fit_pool();
  }
  changed_.notify_all();
  changed_.wait(lock, [&] {
    const auto e = entries_.find(t);
    return e != entries_.end() && e->second.ready;
  });
  Entry& e = entries_[t];
  if (e.error) {
    const std::exception_ptr error = e.error;
    entries_.erase(t);  // a later get() tries again
    stats_.held_bytes -= stats_.step_bytes;
    std::rethrow_exception(error);
  }
  StreamedStep out = e.step;
  out.wait_ms = ahead ? 0 : ms_since(t0);
  out.read_ahead = ahead;
  return out;
}

std::optional<Volume> StepStream::ready(std::int64_t t) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto e = entries_.find(t);
  if (e == entries_.end() || !e->second.ready || e->second.error) return std::nullopt;
  return e->second.step.volume;
}

StreamStats StepStream::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats s = stats_;
  s.held_bytes += kept_bytes();
  s.reused = pool_->reused();
  return s;
}

}  // namespace isocast
