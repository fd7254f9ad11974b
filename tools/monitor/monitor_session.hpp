// SPDX-License-Identifier: Apache-2.0
#pragma once

// What `fidpose monitor` makes of the messages of a node: a line per pose (throttled), a line per health
// message, and at the end a summary: counts per status, latency percentiles and, with the scene's truth,
// the accuracy (per-axis RMS errors, mean NEES, 95 % coverage, as `fidpose eval` computes them).
// Independent of the transport: the command feeds it decoded messages.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fidpose/health_t.hpp"
#include "fidpose/pose_t.hpp"
#include "tools/common/evaluation/lcm_log_poses.hpp"
#include "tools/common/evaluation/lcm_log_truth.hpp"

namespace fidpose::tools {

/// How the session prints.
struct MonitorOptions {
  bool quiet = false;               ///< no live lines, only the summary
  double max_pose_lines_per_s = 0;  ///< > 0: at most this many pose lines a second (a terminal); 0: all
  int loop_frames = 0;              ///< LoopTruth::sceneFrame's override of the truth period (0: none)
};

/// The state of one monitoring run.
class MonitorSession {
 public:
  /// `truth` (borrowed, may be null) is the scene the node renders; `target` its index there.
  MonitorSession(const LoopTruth* truth, int target, MonitorOptions options);

  /// Takes one pose received at `now_us` (the monitor's monotonic clock, microseconds). Returns the line
  /// to print (no newline), or "" when quiet or throttled.
  std::string onPose(const fidpose::pose_t& msg, std::int64_t now_us);
  /// Takes one health message; returns its line ("" when quiet).
  std::string onHealth(const fidpose::health_t& msg);
  /// Counts a message on `channel` that did not decode; returns the line naming why ("" when quiet and
  /// not the first refusal on that channel).
  std::string onRefused(const std::string& channel, const std::string& why);

  /// Poses received so far.
  [[nodiscard]] int poses() const { return static_cast<int>(poses_.size()); }
  /// Health messages received so far.
  [[nodiscard]] int healthMessages() const { return health_count_; }
  /// The final summary (several lines, newline-terminated).
  [[nodiscard]] std::string summary() const;

 private:
  const LoopTruth* truth_;
  int target_;
  MonitorOptions options_;
  std::vector<NodePose> poses_;
  std::map<std::string, int> refused_;
  int health_count_ = 0;
  std::int64_t last_line_us_ = 0;
  bool printed_any_ = false;
  std::int8_t last_status_ = -1;
  std::int64_t frame_gaps_ = 0;
  std::int64_t suppressed_ = 0;
};

/// The pose line of `msg` (no newline): frame, status, position mm, Z-Y-X deg, sigmas, markers, latency.
std::string poseLine(const fidpose::pose_t& msg);
/// The health line of `msg` (no newline).
std::string healthLine(const fidpose::health_t& msg);
/// The `q`-quantile (0..1, nearest rank) of `values`, which it sorts; NaN when empty.
double nearestRankQuantile(std::vector<double>* values, double q);

}  // namespace fidpose::tools
