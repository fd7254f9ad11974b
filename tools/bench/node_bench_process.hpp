// SPDX-License-Identifier: Apache-2.0
#pragma once

// Helpers of `fidpose bench --node` (node_bench.hpp) that deal with the fidpose-node process: finding the
// binary, running it pinned to one core with a time limit, reading its summary line, pinning this thread.

#include <sched.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fidpose::tools {

/// The fidpose-node binary to run: `explicit_path` when not empty (it must be executable), else
/// `<build>/firmware/node/fidpose-node` in a folder above this program (/proc/self/exe), else the first
/// `fidpose-node` on PATH. Throws ToolError naming the places looked in when there is none.
std::string findNodeBinary(const std::string& explicit_path);

/// How a child process ended.
struct ProcessOutcome {
  bool started = false;    ///< fork and exec succeeded
  bool timed_out = false;  ///< killed (SIGKILL) after the time limit
  int exit_code = -1;      ///< its exit status; -1 when killed by a signal or not started
  int signal = 0;          ///< the signal that ended it, 0 when none
  double wall_s = 0.0;     ///< from fork to its end, seconds
  std::string output;      ///< what it wrote to stdout and stderr (also in the log file)
};

/// Runs `binary` with `args`, its affinity set to the single core `cpu` before exec (so every thread it
/// starts runs there, as `taskset -c cpu`), stdout and stderr to `log_path`; killed after `timeout_s`
/// seconds. Throws ToolError when the log file cannot be created.
ProcessOutcome runPinnedProcess(const std::string& binary, const std::vector<std::string>& args, int cpu,
                                const std::string& log_path, double timeout_s);

/// The numbers of fidpose-node's exit line "fidpose-node summary: frames N drops N fps X latency_p50_us N
/// latency_p99_us N cpu_us_per_frame X".
struct NodeSummary {
  std::uint64_t frames = 0;
  std::uint64_t drops = 0;
  double fps = 0.0;
  double latency_p50_us = 0.0;
  double latency_p99_us = 0.0;
  double cpu_us_per_frame = 0.0;
};

/// The last summary line in `output`; nothing when there is none or a field is missing or not a number.
std::optional<NodeSummary> parseNodeSummary(const std::string& output);

/// Pins the calling thread to the single core `cpu` while it lives and restores its former affinity
/// afterwards. ok() is false when the core cannot be used (the thread then runs where it did).
class ThreadPin {
 public:
  explicit ThreadPin(int cpu);
  ~ThreadPin();
  ThreadPin(const ThreadPin&) = delete;
  ThreadPin& operator=(const ThreadPin&) = delete;
  /// True when the thread is pinned.
  [[nodiscard]] bool ok() const { return pinned_; }

 private:
  cpu_set_t previous_{};
  bool pinned_ = false;
};

/// CPU time of the calling thread, nanoseconds (CLOCK_THREAD_CPUTIME_ID).
std::int64_t threadCpuTimeNs();

}  // namespace fidpose::tools
