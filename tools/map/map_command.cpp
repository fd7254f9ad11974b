// SPDX-License-Identifier: Apache-2.0
#include "tools/map/map_command.hpp"

#include <charconv>
#include <chrono>
#include <climits>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <lcm/lcm.h>

#include "platform/crypto/hmac_sha256.hpp"
#include "platform/lcm/channels.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "tools/common/cli/args.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/map_file.hpp"
#include "tools/map/map_upload_message.hpp"

namespace fidpose::tools {
namespace {

constexpr const char* kUsage = R"(usage: fidpose map upload MAP --key KEY [options]

Signs the marker map file MAP (src/map/marker_map_format.md) for one node with the pre-shared key KEY
(HMAC-SHA256, map upload protocol v2), publishes it on the node's map upload channel and waits for the
node's ack. Only an ack signed with KEY by that node for this very upload counts; any other message on
the ack channel is reported ("ignored an unauthenticated ack") and the wait goes on.

options:
  --key KEY          key file: 64..256 hex digits, '#' comment lines allowed (openssl rand -hex 32)
  --url URL          LCM URL (default: LCM's default, $LCM_DEFAULT_URL or udpm://239.255.76.67:7667)
  --prefix P         channel prefix of the node (default: none, FIDPOSE_MAP_UPLOAD / FIDPOSE_MAP_ACK)
  --map-version N    map version to send, > 0 (default: the file's `version`)
  --seq N            sender sequence, > 0 (default: wall-clock microseconds, increasing across runs)
  --key-id N         id of the key the node knows it by, > 0 (default: 1)
  --node ID          id of the node the map is for (its map.node_id), > 0 (default: 1, a node's own
                     default); another node refuses the upload
  --timeout S        seconds to wait for the ack (default: 5)

exit status: 0 accepted; 1 error (file, key, LCM); 2 usage; 3 refused by the node (its reason is
printed); 4 no authenticated ack within the timeout (a refusal for a bad signature or an unknown key id
is unsigned, so it ends here too, with the node's reason printed as ignored).
)";

constexpr int kExitRefused = 3;
constexpr int kExitTimeout = 4;

template <typename Int>
std::optional<Int> integerOption(const ParsedArgs& args, const std::string& name, Int min_value) {
  const std::optional<std::string> text = args.value(name);
  if (!text) return std::nullopt;
  Int value = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, value);
  if (ec != std::errc() || ptr != end || value < min_value) {
    throw UsageError("option '--" + name + "' needs an integer >= " + std::to_string(min_value) + ", got '" +
                     *text + "'");
  }
  return value;
}

double timeoutOption(const ParsedArgs& args) {
  const std::optional<std::string> text = args.value("timeout");
  if (!text) return 5.0;
  double seconds = 0.0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, seconds);
  if (ec != std::errc() || ptr != end || !(seconds > 0.0) || seconds > 3600.0) {
    throw UsageError("option '--timeout' needs seconds in (0, 3600], got '" + *text + "'");
  }
  return seconds;
}

/// Receives map_ack_t messages and keeps the first that answers the upload (checkMapAck); reports the
/// others ("ignored an unauthenticated ack") and goes on waiting.
class AckWaiter {
 public:
  AckWaiter(const platform::HmacKey& key, const MapUploadFields& fields, const platform::Digest256& digest)
      : key_(key), fields_(fields), digest_(digest) {}

  /// LCM's C callback (lcm-cpp's templated subscription trips UBSan's type check inside LCM's header).
  static void onMessage(const lcm_recv_buf_t* buffer, const char* /*channel*/, void* user) {
    static_cast<AckWaiter*>(user)->onAck(buffer);
  }

  void onAck(const lcm_recv_buf_t* buffer) {
    if (ack_) return;
    map_ack_t ack{};
    const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(buffer->data),
                                              buffer->data_size);
    const std::string why = checkMapAck(bytes, key_, fields_, digest_, &ack);
    if (why.empty()) {
      ack_ = ack;
      return;
    }
    ++ignored_;
    if (ignored_ > kReportedIgnored) return;
    std::string says;
    if (platform::decodeChecked(bytes, 4096, &ack).ok()) {
      says = std::string("; it says: ") + (ack.accepted ? "accepted" : "refused") + ", " +
             std::string(mapAckReasonName(ack.reason)) + ": " + std::string(platform::mapAckReasonText(ack));
    }
    std::fprintf(stderr, "fidpose map: ignored an unauthenticated ack (%s%s)\n", why.c_str(), says.c_str());
    if (ignored_ == kReportedIgnored)
      std::fprintf(stderr, "fidpose map: (further ignored acks are counted)\n");
  }

  [[nodiscard]] const std::optional<map_ack_t>& ack() const { return ack_; }
  [[nodiscard]] int ignored() const { return ignored_; }

 private:
  static constexpr int kReportedIgnored = 5;
  const platform::HmacKey& key_;
  MapUploadFields fields_;
  platform::Digest256 digest_;
  std::optional<map_ack_t> ack_;
  int ignored_ = 0;
};

int runUpload(const ParsedArgs& args, const std::string& map_path) {
  const std::optional<std::string> key_path = args.value("key");
  if (!key_path) throw UsageError("--key KEY is required");
  const double timeout_s = timeoutOption(args);
  const std::optional<std::int32_t> version_option = integerOption<std::int32_t>(args, "map-version", 1);
  const std::optional<std::int64_t> seq_option = integerOption<std::int64_t>(args, "seq", 1);
  const std::int32_t key_id = integerOption<std::int32_t>(args, "key-id", 1).value_or(1);
  const std::int32_t node_id =
      integerOption<std::int32_t>(args, "node", 1).value_or(platform::kDefaultMapNodeId);
  platform::ChannelNames channels;
  if (const Status s = platform::makeChannelNames(args.value("prefix").value_or(""), &channels); !s.ok()) {
    throw UsageError(std::string("option '--prefix': ") + s.detail);
  }

  MarkerMap map;
  loadMarkerMapFile(map_path, &map);
  platform::HmacKey key;
  std::string error;
  if (!platform::loadKeyFile(*key_path, &key, &error).ok()) throw ToolError(error);

  MapUploadFields fields;
  if (version_option) {
    fields.version = *version_option;
  } else if (map.version() <= 0 || map.version() > INT32_MAX) {
    throw ToolError(
        "map '" + map_path + "': version " + std::to_string(map.version()) +
        " cannot be sent (an upload needs 1..2147483647); raise `version:` or pass --map-version");
  } else {
    fields.version = static_cast<std::int32_t>(map.version());
  }
  fields.sender_seq = seq_option.value_or(wallClockSequence());
  fields.key_id = key_id;
  fields.node_id = node_id;
  fields.utime = wallClockSequence();
  const std::vector<std::uint8_t> bytes = encodeSignedMapUpload(buildMapUpload(map, fields), key);
  platform::Digest256 digest{};
  if (!platform::sha256(bytes, &digest)) throw ToolError("libcrypto SHA-256 failed");

  const std::string url = args.value("url").value_or("");
  const std::unique_ptr<lcm_t, void (*)(lcm_t*)> lcm(lcm_create(url.empty() ? nullptr : url.c_str()),
                                                     &lcm_destroy);
  if (lcm == nullptr) throw ToolError("cannot open LCM at '" + (url.empty() ? "(default)" : url) + "'");
  AckWaiter waiter(key, fields, digest);
  lcm_subscription_t* subscription =
      lcm_subscribe(lcm.get(), channels.map_ack.c_str(), &AckWaiter::onMessage, &waiter);
  if (subscription == nullptr) throw ToolError("cannot subscribe to " + channels.map_ack);
  if (lcm_publish(lcm.get(), channels.map_upload.c_str(), bytes.data(),
                  static_cast<unsigned>(bytes.size())) != 0) {
    throw ToolError("cannot publish on " + channels.map_upload);
  }
  std::printf("sent map '%s' (%zu markers, version %d, sender_seq %lld, %zu bytes) for node %d on %s\n",
              map_path.c_str(), map.size(), static_cast<int>(fields.version),
              static_cast<long long>(fields.sender_seq), bytes.size(), static_cast<int>(fields.node_id),
              channels.map_upload.c_str());
  std::fflush(stdout);

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!waiter.ack()) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    if (lcm_handle_timeout(lcm.get(), static_cast<int>(left.count())) < 0)
      throw ToolError("LCM receive failed");
  }
  lcm_unsubscribe(lcm.get(), subscription);
  if (!waiter.ack()) {
    std::fprintf(
        stderr,
        "fidpose map: error: no authenticated ack on %s within %.3g s (%d ignored; is node %d running, "
        "with prefix '%s', on this LCM URL, with this key?)\n",
        channels.map_ack.c_str(), timeout_s, waiter.ignored(), static_cast<int>(fields.node_id),
        args.value("prefix").value_or("").c_str());
    return kExitTimeout;
  }
  const map_ack_t& ack = *waiter.ack();
  const std::string text(platform::mapAckReasonText(ack));
  if (ack.accepted && ack.reason == map_ack_t::REASON_ACCEPTED) {
    std::printf("accepted: map version %d is in use from the next frame\n",
                static_cast<int>(ack.active_version));
    return 0;
  }
  std::fprintf(stderr, "fidpose map: refused by the node: %s: %s (map in use: version %d)\n",
               std::string(mapAckReasonName(ack.reason)).c_str(), text.c_str(),
               static_cast<int>(ack.active_version));
  return kExitRefused;
}

int run(const std::vector<std::string>& raw) {
  const ParsedArgs args(raw, {{"key", true},
                              {"url", true},
                              {"prefix", true},
                              {"map-version", true},
                              {"seq", true},
                              {"key-id", true},
                              {"node", true},
                              {"timeout", true}});
  if (args.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const std::vector<std::string>& positional = args.positional();
  if (positional.empty()) throw UsageError("missing the action ('upload')");
  if (positional[0] != "upload") throw UsageError("unknown action '" + positional[0] + "' (only 'upload')");
  if (positional.size() != 2) throw UsageError("'map upload' takes one MAP file");
  return runUpload(args, positional[1]);
}

}  // namespace

const Subcommand& mapSubcommand() {
  static const Subcommand command{"map", "sign and upload a marker map to a node, wait for its ack", kUsage,
                                  run};
  return command;
}

}  // namespace fidpose::tools
