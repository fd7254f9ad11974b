// SPDX-License-Identifier: Apache-2.0
#pragma once

// Runs the real fidpose-node for the integration tests: writes its config, starts it as a child process
// (stdout and stderr to a log file), and stops it with SIGINT or SIGTERM (then SIGKILL after a grace
// period), or kills it. A subscriber collects what it publishes over LCM. Every test runs inside a private
// network namespace (tests/support/netns_run.sh) and uses a ttl=0 LCM URL besides, so nothing leaves the
// machine.

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <lcm/lcm.h>
#include <lcm/lcm-cpp.hpp>

#include "fidpose/health_t.hpp"
#include "fidpose/image_t.hpp"
#include "fidpose/map_ack_t.hpp"
#include "fidpose/pose_t.hpp"
#include "platform/lcm/channels.hpp"

namespace fidpose::test {

/// The LCM URL of the tests: the node's default group with ttl=0, and receive buffers large enough for
/// a few full bench frames (each about 1.2 MB of datagrams).
inline const char* const kTestLcmUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

/// The fidpose-node these tests run: $FIDPOSE_TEST_NODE_BINARY when set (the tsan phase runs them on a
/// ThreadSanitizer build of the node), else this build's.
std::string nodeBinary();

/// True when the node is this optimised build's own, so that its timing can be held to a bound; false under
/// a sanitizer or with a node from another build.
bool nodeTimed();

/// A fresh folder for one test under the build tree.
std::filesystem::path nodeScratchDir(const std::string& name);

/// The mock-up scene with a cheaper camera (no supersampling, one sub-exposure) so the node renders
/// quickly, written into `dir`; returns its path.
std::filesystem::path writeFastScene(const std::filesystem::path& dir);

/// The sim camera on `scene` with uploads enabled (key dir/map.key, see writeKey; store dir/map.store,
/// provisioned at the first start, a bench, unless `store_provision` is "off"; the scene's nominal map as
/// map.initial: with a key and no initial map the node starts from the map manager's empty map instead of
/// the scene's), on kTestLcmUrl. `map_extra` is appended inside the map section's flow mapping
/// (", node_id: 2").
std::string simNodeConfig(const std::filesystem::path& dir, const std::filesystem::path& scene,
                          const std::string& map_extra = "", const std::string& store_provision = "auto");

/// A node on the lcm camera backend (a HIL bench: frames on FIDPOSE_IMAGE up to max_width x max_height)
/// with the scene's calibration and nominal map written to dir/camera.yaml and dir/mockup.map.yaml, the
/// tests' key at dir/map.key (writeKey) and the store dir/map.store provisioned at the first start, on
/// kTestLcmUrl, health every `health_period_s`.
/// `map_extra` is appended inside the map section (", node_id: 2"), `prefix` is the node's channel prefix
/// and `image_channel` the channel it takes frames from.
std::string lcmBenchConfig(const std::filesystem::path& dir, const std::filesystem::path& scene,
                           int max_width, int max_height, double health_period_s,
                           const std::string& map_extra = "", const std::string& prefix = "",
                           const std::string& image_channel = "FIDPOSE_IMAGE");

/// Writes the tests' upload key (a fixed 32-byte key, mode 0600) to `path`.
void writeKey(const std::filesystem::path& path);

/// The whole text of a file (empty when missing).
std::string readText(const std::filesystem::path& path);

/// One running fidpose-node.
class NodeProcess {
 public:
  /// Writes `config_yaml` to dir/node.yaml and starts the node on it (extra arguments after --config).
  NodeProcess(const std::filesystem::path& dir, const std::string& config_yaml,
              const std::vector<std::string>& extra_args = {});
  ~NodeProcess();
  NodeProcess(const NodeProcess&) = delete;
  NodeProcess& operator=(const NodeProcess&) = delete;

  /// True while the child has not exited.
  bool running();
  /// Sends `sig` (SIGINT by default) and waits up to `grace`; SIGKILL after it. Returns the exit status
  /// (128 + signal when killed by one).
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000), int sig = SIGINT);
  /// Kills the node with SIGKILL at once and reaps it; returns 128 + the signal that ended it (or its exit
  /// status when it had already exited).
  int kill();
  /// The child's process id (-1 once reaped).
  [[nodiscard]] pid_t pid() const { return pid_; }
  /// The node's output so far.
  [[nodiscard]] std::string log() const;

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  std::filesystem::path log_path_;
};

/// Collects the node's messages: poses, health, map acks, and messages that failed to decode.
class NodeListener {
 public:
  explicit NodeListener(const std::string& prefix = "");

  /// Handles messages until `done()` holds or `timeout` passes; true when `done()` held.
  bool waitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout);
  /// Publishes raw bytes on a channel.
  void publish(const std::string& channel, const std::vector<std::uint8_t>& bytes);

  [[nodiscard]] const platform::ChannelNames& channels() const { return channels_; }
  [[nodiscard]] lcm::LCM& lcm() { return lcm_; }

  std::vector<fidpose::pose_t> poses;
  std::vector<fidpose::health_t> health;
  std::vector<fidpose::map_ack_t> acks;
  std::vector<std::vector<std::uint8_t>> uploads;  ///< raw map uploads seen (from any sender)
  int refused = 0;                                 ///< messages that did not decode

 private:
  void onPose(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onHealth(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onAck(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onUpload(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  lcm::LCM lcm_;
  platform::ChannelNames channels_;
};

/// Runs a program with arguments, waits for it, returns its exit status; its output goes to `log`.
int runProgram(const std::vector<std::string>& argv, const std::filesystem::path& log);

/// The result of one `fidpose map upload` run: its exit status and its output.
struct UploadRun {
  int rc = -1;
  std::string output;
};

/// Runs `fidpose map upload MAP --url kTestLcmUrl ARGS...` while `listener` keeps receiving (and `answer`,
/// when given, is called after every receive pass: a forger's turn).
UploadRun uploadWith(const std::filesystem::path& dir, const std::filesystem::path& map,
                     const std::vector<std::string>& args, NodeListener* listener,
                     const std::function<void()>& answer = {});

/// A map file of the scene's nominal map as dir/map_v<version>.yaml; returns its path.
std::filesystem::path writeMap(const std::filesystem::path& dir, const std::filesystem::path& scene,
                               int version);

/// An 8-bit grey image_t of `width` x `height` (stride = width, scale 1), its pixels zero.
fidpose::image_t grayImageMessage(int width, int height);

/// The encoding of a 64x48 image_t whose pixel format lies (7): it passes the fingerprint and fails the
/// field checks.
std::vector<std::uint8_t> lyingImageMessage();

/// `size` (>= 8) bytes behind map_upload_t's fingerprint, the rest zero: an upload that passes the
/// fingerprint and fails the counts, refused before the HMAC.
std::vector<std::uint8_t> fingerprintedJunkUpload(std::size_t size = 108);

/// CLOCK_MONOTONIC in microseconds: the clock a bench sender stamps frames with.
std::int64_t monotonicUs();

/// Sleeps until `t0 + k` frame periods of 30 Hz, so a stream keeps its rate whatever publishing costs.
void paceFrame(std::chrono::steady_clock::time_point t0, int k);

/// A bench camera: the fast mock-up scene's first `frames` frames rendered once, published as image_t on
/// FIDPOSE_IMAGE by frame_seq and utime on demand, and the config of a node on the lcm backend taking
/// them (lcmBenchConfig, health every 0.5 s, `map_extra` in its map section).
class BenchStream {
 public:
  BenchStream(const std::filesystem::path& dir, int frames, const std::string& map_extra = "");

  [[nodiscard]] const std::string& config() const { return config_; }
  [[nodiscard]] const std::filesystem::path& scene() const { return scene_; }

  /// Publishes scene frame (seq mod frames) with `utime` through `lcm` (lcm_publish is thread-safe); false
  /// when it could not (checked by the caller's thread: Catch's assertions are for the test's thread only).
  bool publish(lcm_t* lcm, std::int64_t seq, std::int64_t utime);

 private:
  std::filesystem::path scene_;
  std::string config_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::vector<std::uint8_t>> pixels_;
  fidpose::image_t image_{};
  std::vector<std::uint8_t> wire_;
};

/// Poses with status OK among `poses`.
int countOk(const std::vector<fidpose::pose_t>& poses);

}  // namespace fidpose::test
