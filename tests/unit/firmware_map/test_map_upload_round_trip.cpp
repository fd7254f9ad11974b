// `fidpose map upload` against a map manager answering over LCM (ttl=0, a channel prefix of its own):
// exit 0 when accepted, 3 with the node's reason when refused, 4 when no ack comes.
#include <catch2/catch.hpp>

#include <atomic>
#include <fstream>
#include <string>
#include <thread>

#include <lcm/lcm.h>
#include <unistd.h>

#include "platform/lcm/channels.hpp"
#include "platform/lcm/fixed_encoder.hpp"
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
  Responder(const std::string& prefix, test::TestNode* node) : node_(node), lcm_(lcm_create(kUrl)) {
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

 private:
  static void onMessage(const lcm_recv_buf_t* buffer, const char* /*channel*/, void* user) {
    static_cast<Responder*>(user)->onUpload(buffer);
  }
  void onUpload(const lcm_recv_buf_t* buffer) {
    map_ack_t ack{};
    node_->manager.handleUpload({static_cast<const std::uint8_t*>(buffer->data), buffer->data_size}, &ack);
    std::uint8_t bytes[512];
    const platform::EncodeResult encoded = platform::encodeInto(ack, bytes);
    if (encoded.ok())
      lcm_publish(lcm_, channels_.map_ack.c_str(), bytes, static_cast<unsigned>(encoded.size));
  }

  test::TestNode* node_;
  lcm_t* lcm_;
  platform::ChannelNames channels_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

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
  CHECK(run({"--key", key, "--seq", "10", "--map-version", "4"}) == 3);        // replayed sequence
  CHECK(run({"--key", key, "--seq", "11"}) == 3);                              // version 3 is in use
  CHECK(run({"--key", wrong_key, "--seq", "12", "--map-version", "4"}) == 3);  // bad signature
  CHECK(run({"--key", key, "--seq", "13", "--map-version", "4", "--key-id", "2"}) == 3);
  CHECK(run({"--key", key, "--seq", "14", "--map-version", "4"}) == 0);
  // Nobody answers on another prefix.
  std::vector<std::string> args = {"upload",     map_path, "--url", kUrl,        "--prefix",
                                   prefix + "X", "--key",  key,     "--timeout", "0.3"};
  CHECK(tools::mapSubcommand().run(args) == 4);
}
