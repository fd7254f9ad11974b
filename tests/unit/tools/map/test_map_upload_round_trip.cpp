// SPDX-License-Identifier: Apache-2.0
// `fidpose map upload` against a map manager answering over LCM (ttl=0, a channel prefix of its own):
// exit 0 when accepted, 3 with the node's reason when refused, 4 when no authenticated ack comes: no
// answer, an unsigned refusal (bad signature, unknown key id), an ack from another node, or forged acks.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include <lcm/lcm.h>
#include <unistd.h>

#include "platform/crypto/hmac_sha256.hpp"
#include "platform/crypto/map_upload_signature.hpp"
#include "platform/lcm/channels.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "tools/map/map_command.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;

namespace {

constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";

/// A map manager behind LCM: answers every upload on its channel with an ack, on its own thread. It uses
/// LCM's C API, as the node does (lcm-cpp's templated subscription, with a second lcm instance in the same
/// process, trips UBSan's type check inside LCM's own header).
class Responder {
 public:
  /// What answers an upload: the map manager, or a forger without the key that answers "accepted"
  /// (unsigned, signed with another key, or a genuine signed ack of an earlier upload re-sent).
  enum class Mode { kNode, kForgeUnsigned, kForgeOtherKey, kReplayAck };

  Responder(const std::string& prefix, test::TestNode* node, Mode mode = Mode::kNode)
      : node_(node), mode_(mode), lcm_(lcm_create(kUrl)) {
    REQUIRE(platform::makeChannelNames(prefix, &channels_).ok());
    if (lcm_ == nullptr) return;
    lcm_subscribe(lcm_, channels_.map_upload.c_str(), &Responder::onMessage, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_handle_timeout(lcm_, 20);
    });
  }
  ~Responder() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (lcm_ != nullptr) lcm_destroy(lcm_);
  }
  Responder(const Responder&) = delete;
  Responder& operator=(const Responder&) = delete;
  bool good() const { return lcm_ != nullptr; }
  /// The last ack sent in Mode::kNode (read after the responder's thread has answered).
  [[nodiscard]] std::optional<map_ack_t> lastAck() const { return last_; }
  /// The ack Mode::kReplayAck sends to every upload.
  void setReplay(const map_ack_t& ack) { replay_ = ack; }

 private:
  static void onMessage(const lcm_recv_buf_t* buffer, const char* /*channel*/, void* user) {
    static_cast<Responder*>(user)->onUpload(buffer);
  }
  void onUpload(const lcm_recv_buf_t* buffer) {
    map_ack_t ack{};
    const std::span<const std::uint8_t> upload(static_cast<const std::uint8_t*>(buffer->data),
                                               buffer->data_size);
    if (mode_ == Mode::kNode) {
      if (!node_->manager.handleUpload(upload, &ack)) return;
      last_ = ack;
    } else if (mode_ == Mode::kReplayAck) {
      ack = replay_;  // a genuine ack of an earlier upload, whatever is asked now
    } else {
      platform::MapUploadHeader header;
      if (!platform::readMapUploadHeader(upload, &header) || !test::forgedAcceptedAck(upload, &ack)) return;
      if (mode_ == Mode::kForgeOtherKey) {
        platform::HmacKey other;
        test::makeKey(0x99, &other);
        REQUIRE(platform::signMapAck(other, header.key_id, &ack).ok());
      }
    }
    std::uint8_t bytes[512];
    const platform::EncodeResult encoded = platform::encodeInto(ack, bytes);
    if (encoded.ok())
      lcm_publish(lcm_, channels_.map_ack.c_str(), bytes, static_cast<unsigned>(encoded.size));
  }

  test::TestNode* node_;
  Mode mode_;
  std::optional<map_ack_t> last_;
  map_ack_t replay_{};
  lcm_t* lcm_;
  platform::ChannelNames channels_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Runs `run` with stderr going to a file; its exit status and what it wrote there.
template <typename Run>
std::pair<int, std::string> withStderr(const std::string& path, Run run) {
  std::fflush(stderr);
  const int saved = ::dup(2);
  FILE* file = std::fopen(path.c_str(), "w");
  REQUIRE(file != nullptr);
  ::dup2(::fileno(file), 2);
  const int rc = run();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::fclose(file);
  return {rc, test::readFile(path)};
}

}  // namespace

TEST_CASE("map upload exits with the node's verdict or a timeout", "[firmware_map][tools][lcm]") {
  const std::string dir = test::makeTempDir("round_trip");
  const std::string prefix = "MAPTEST" + std::to_string(::getpid());
  test::TestNode node(dir, 16);
  REQUIRE(node.init().ok());
  Responder responder(prefix, &node);
  if (!responder.good()) {
    WARN("LCM multicast unavailable here: skipped");
    return;
  }
  const std::string map_path = dir + "/map.yml";
  std::ofstream(map_path)
      << "fidpose_map: 1\nname: rt\nversion: 3\nmarkers:\n"
         "  - {id: 7, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}\n";
  const std::string key = node.config.key_path;
  const std::string wrong_key = test::writeKeyFile(dir, "wrong.hex", 0x13);
  const auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"upload", map_path, "--url", kUrl, "--prefix", prefix, "--timeout", "3"};
    args.insert(args.end(), extra.begin(), extra.end());
    return tools::mapSubcommand().run(args);
  };
  CHECK(run({"--key", key, "--seq", "10"}) == 0);
  REQUIRE(node.manager.takePending(&node.active, &node.version));
  CHECK(node.version == 3);
  CHECK(run({"--key", key, "--seq", "10", "--map-version", "4"}) == 3);  // replayed sequence (signed ack)
  CHECK(run({"--key", key, "--seq", "11"}) == 3);                        // version 3 is in use
  // Refusals the node cannot sign (bad signature, unknown key id) and an ack from another node than the
  // one addressed are ignored: the tool waits out its timeout.
  const auto ignored = [&](std::vector<std::string> extra, const char* why) {
    extra.insert(extra.end(), {"--timeout", "1"});
    const auto [rc, err] = withStderr(dir + "/stderr.txt", [&] { return run(extra); });
    INFO(err);
    CHECK(rc == 4);
    CHECK(err.find("ignored an unauthenticated ack (") != std::string::npos);
    CHECK(err.find(why) != std::string::npos);
  };
  ignored({"--key", wrong_key, "--seq", "12", "--map-version", "4"},
          "unsigned; it says: refused, bad signature");
  ignored({"--key", key, "--seq", "13", "--map-version", "4", "--key-id", "2"}, "unsigned");
  ignored({"--key", key, "--seq", "13", "--map-version", "4", "--node", "2"}, "from node 1, not node 2");
  CHECK_FALSE(node.manager.takePending(&node.active, &node.version));
  CHECK(run({"--key", key, "--seq", "14", "--map-version", "4"}) == 0);
  // Nobody answers on another prefix.
  std::vector<std::string> args = {"upload",     map_path, "--url", kUrl,        "--prefix",
                                   prefix + "X", "--key",  key,     "--timeout", "0.3"};
  CHECK(tools::mapSubcommand().run(args) == 4);
}

TEST_CASE("map upload ignores forged and replayed acks and times out", "[firmware_map][tools][lcm]") {
  const std::string dir = test::makeTempDir("forged_ack");
  const std::string prefix = "FORGE" + std::to_string(::getpid());
  test::TestNode node(dir, 16);
  REQUIRE(node.init().ok());
  const std::string map_path = dir + "/map.yml";
  std::ofstream(map_path)
      << "fidpose_map: 1\nname: rt\nversion: 3\nmarkers:\n"
         "  - {id: 7, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}\n";
  const auto attempt = [&](Responder::Mode mode, const char* seq, const char* why,
                           const map_ack_t& replay = map_ack_t{}) {
    Responder responder(prefix, &node, mode);
    responder.setReplay(replay);
    if (!responder.good()) {
      WARN("LCM multicast unavailable here: skipped");
      return;
    }
    const std::vector<std::string> args = {"upload",   map_path, "--url",     kUrl,
                                           "--prefix", prefix,   "--key",     node.config.key_path,
                                           "--seq",    seq,      "--timeout", "1"};
    const auto [rc, err] = withStderr(dir + "/stderr.txt", [&] { return tools::mapSubcommand().run(args); });
    INFO(err);
    CHECK(rc == 4);
    CHECK(err.find(std::string("ignored an unauthenticated ack (") + why) != std::string::npos);
    CHECK(err.find("no authenticated ack") != std::string::npos);
  };
  SECTION("unsigned") { attempt(Responder::Mode::kForgeUnsigned, "20", "unsigned; it says: accepted"); }
  SECTION("signed with another key") {
    attempt(Responder::Mode::kForgeOtherKey, "20", "signature does not verify");
  }
  SECTION("a genuine ack of another upload") {
    map_ack_t genuine_ack{};
    {
      Responder genuine(prefix, &node, Responder::Mode::kNode);
      if (!genuine.good()) return;
      const std::vector<std::string> args = {"upload",   map_path, "--url",     kUrl,
                                             "--prefix", prefix,   "--key",     node.config.key_path,
                                             "--seq",    "20",     "--timeout", "3"};
      REQUIRE(tools::mapSubcommand().run(args) == 0);
      REQUIRE(genuine.lastAck().has_value());
      genuine_ack = *genuine.lastAck();
    }
    // A forger re-sends that accepted, genuinely signed ack to the next upload.
    attempt(Responder::Mode::kReplayAck, "21", "answers another upload", genuine_ack);
  }
}
