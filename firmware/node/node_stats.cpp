// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/node_stats.hpp"

namespace fidpose::node {

namespace {

StatsWindow summarise(const LatencyHistogram& h, std::int64_t from_ns, std::int64_t to_ns) {
  StatsWindow w;
  w.frames = h.count();
  w.seconds = static_cast<double>(to_ns - from_ns) * 1e-9;
  w.fps = w.seconds > 0.0 ? static_cast<double>(w.frames) / w.seconds : 0.0;
  if (w.frames > 0) {
    w.latency_p50_us = h.percentileUs(0.50);
    w.latency_p99_us = h.percentileUs(0.99);
    w.latency_max_us = h.maxUs();
  }
  return w;
}

}  // namespace

void NodeStats::start(std::int64_t t_ns) {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  window_.clear();
  total_.clear();
  start_ns_ = window_start_ns_ = t_ns;
  cpu_total_us_ = 0;
}

void NodeStats::recordFrame(std::int64_t latency_us, std::int64_t cpu_us) {
  {
    const std::lock_guard<platform::PiMutex> lock(mutex_);
    window_.add(latency_us);
    total_.add(latency_us);
    cpu_total_us_ += cpu_us;
  }
  frames_processed.fetch_add(1, std::memory_order_relaxed);
}

StatsWindow NodeStats::takeWindow(std::int64_t t_ns) {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  const StatsWindow w = summarise(window_, window_start_ns_, t_ns);
  window_.clear();
  window_start_ns_ = t_ns;
  return w;
}

StatsWindow NodeStats::runSummary(std::int64_t t_ns) const {
  const std::lock_guard<platform::PiMutex> lock(mutex_);
  StatsWindow w = summarise(total_, start_ns_, t_ns);
  if (w.frames > 0) w.cpu_us_per_frame = static_cast<double>(cpu_total_us_) / static_cast<double>(w.frames);
  return w;
}

}  // namespace fidpose::node
