// SPDX-License-Identifier: Apache-2.0
#include "tools/monitor/monitor_command.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <span>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "platform/lcm/channels.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/member_subscription.hpp"
#include "tools/common/cli/args.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/monitor/monitor_session.hpp"

namespace fidpose::tools {
namespace {

constexpr const char* kUsage =
    R"(usage: fidpose monitor [--url URL] [--prefix P] [--scene SCENE] [--target NAME] [--frames N]
                      [--timeout S] [--loop-frames N] [--quiet]

Subscribes to a node's pose and health channels and prints a line per pose (status, position mm, Z-Y-X
angles deg, their sigmas, markers used, latency; a few lines a second on a terminal) and a line per
health message. Ends after N poses, after S seconds without a message, or on Ctrl-C, and prints a
summary: poses per status, latency p50/p99 and, with --scene, the accuracy against the truth.

  --url URL         LCM provider (default: LCM's default, or $LCM_DEFAULT_URL)
  --prefix P        the node's channel prefix (default none: FIDPOSE_POSE, FIDPOSE_HEALTH)
  --scene SCENE     the scene the node's sim camera renders (a scene file, or the truth.jsonl of
                    'fidpose sim'): each pose is compared with the truth of scene frame
                    frame_seq mod (frames of the scene)
  --target NAME     the target the poses are of (default: the scene's only target)
  --frames N        stop after N poses
  --timeout S       stop after S seconds without any message (default 10, at most 86400; 0: never)
  --loop-frames N   the period of frame_seq when the node replays N prerendered frames
  --quiet           no live lines, only the summary
)";

volatile std::sig_atomic_t g_interrupted = 0;

void onSigint(int) { g_interrupted = 1; }

std::int64_t monotonicUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class Receiver {
 public:
  Receiver(MonitorSession* session, platform::ChannelNames channels)
      : session_(session), channels_(std::move(channels)) {}

  void onPose(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    last_message_us_ = monotonicUs();
    fidpose::pose_t msg{};
    const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size);
    const Status s =
        platform::decodeChecked(bytes, platform::MessageRules<fidpose::pose_t>::encodedSize(), &msg);
    print(s.ok() ? session_->onPose(msg, last_message_us_) : session_->onRefused(channel, why(s)));
  }

  void onHealth(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    last_message_us_ = monotonicUs();
    fidpose::health_t msg{};
    const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size);
    const Status s =
        platform::decodeChecked(bytes, platform::MessageRules<fidpose::health_t>::encodedSize(), &msg);
    print(s.ok() ? session_->onHealth(msg) : session_->onRefused(channel, why(s)));
  }

  [[nodiscard]] std::int64_t lastMessageUs() const { return last_message_us_; }
  void setLastMessageUs(std::int64_t t) { last_message_us_ = t; }

 private:
  static std::string why(const Status& s) { return s.detail != nullptr ? s.detail : "decode failed"; }
  static void print(const std::string& line) {
    if (line.empty()) return;
    std::fputs(line.c_str(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
  }

  MonitorSession* session_;
  platform::ChannelNames channels_;
  std::int64_t last_message_us_ = 0;
};

int run(const std::vector<std::string>& args) {
  const ParsedArgs parsed(args, {{"url", true},
                                 {"prefix", true},
                                 {"scene", true},
                                 {"target", true},
                                 {"frames", true},
                                 {"timeout", true},
                                 {"loop-frames", true},
                                 {"quiet", false},
                                 {"help", false}});
  if (parsed.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!parsed.positional().empty()) throw UsageError("unexpected argument '" + parsed.positional()[0] + "'");
  platform::ChannelNames channels;
  const std::string prefix = parsed.value("prefix").value_or("");
  if (const Status s = platform::makeChannelNames(prefix, &channels); !s.ok()) {
    throw UsageError("--prefix '" + prefix + "': " + (s.detail ? s.detail : "not a channel prefix"));
  }
  // Seconds without a message, at most a day; 0 waits for ever.
  const double timeout_s = parsed.number("timeout", 0.0, 86400.0).value_or(10.0);
  int max_poses = 0;
  if (auto n = parsed.positiveInt("frames")) max_poses = *n;
  MonitorOptions options;
  options.quiet = parsed.has("quiet");
  options.max_pose_lines_per_s = isatty(STDOUT_FILENO) ? 4.0 : 0.0;
  if (auto n = parsed.positiveInt("loop-frames")) options.loop_frames = *n;

  std::optional<LoopTruth> truth;
  int target = 0;
  if (auto scene = parsed.value("scene")) {
    truth = LoopTruth::load(*scene);
    target = truth->chooseTarget(parsed.value("target").value_or(""));
  } else if (parsed.has("target")) {
    throw UsageError("--target goes with --scene");
  }

  const std::string url = parsed.value("url").value_or("");
  lcm::LCM lcm(url);
  if (!lcm.good()) throw ToolError("cannot open LCM" + (url.empty() ? std::string() : " at '" + url + "'"));
  MonitorSession session(truth ? &*truth : nullptr, target, options);
  Receiver receiver(&session, channels);
  // LCM keeps 30 messages per subscription by default and drops the rest while the handler is behind (a
  // log replayed fast, a slow terminal); a deeper queue keeps a burst.
  constexpr int kQueueMessages = 10000;
  if (platform::subscribeMember<Receiver, &Receiver::onPose>(lcm, channels.pose, &receiver, kQueueMessages) ==
          nullptr ||
      platform::subscribeMember<Receiver, &Receiver::onHealth>(lcm, channels.health, &receiver,
                                                               kQueueMessages) == nullptr) {
    throw ToolError("cannot subscribe to " + channels.pose + " and " + channels.health);
  }
  if (!options.quiet) {
    std::printf("fidpose monitor: listening on %s and %s%s\n", channels.pose.c_str(), channels.health.c_str(),
                truth ? (" (truth: " + truth->path() + ")").c_str() : "");
    std::fflush(stdout);
  }

  struct sigaction action {};
  action.sa_handler = onSigint;
  sigemptyset(&action.sa_mask);
  struct sigaction previous_int {
  }, previous_term{};
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
  receiver.setLastMessageUs(monotonicUs());
  std::string ended = "interrupted";
  for (;;) {
    if (g_interrupted) break;
    if (max_poses > 0 && session.poses() >= max_poses) {
      ended = std::to_string(max_poses) + " poses received";
      break;
    }
    if (timeout_s > 0 && static_cast<double>(monotonicUs() - receiver.lastMessageUs()) > timeout_s * 1e6) {
      ended = "no message for " + std::to_string(static_cast<int>(timeout_s)) + " s";
      break;
    }
    const int r = lcm.handleTimeout(100);
    if (r < 0 && !g_interrupted) throw ToolError("LCM receive failed");
  }
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  std::printf("fidpose monitor: stopped (%s)\n", ended.c_str());
  std::fputs(session.summary().c_str(), stdout);
  return session.poses() > 0 ? 0 : 1;
}

}  // namespace

const Subcommand& monitorSubcommand() {
  static const Subcommand command{"monitor", "live view of a node's poses and health over LCM, with accuracy",
                                  kUsage, run};
  return command;
}

}  // namespace fidpose::tools
