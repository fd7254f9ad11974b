// SPDX-License-Identifier: Apache-2.0
// Every LCM decode of the node and the tools (platform/lcm/fixed_encoder.hpp decodeChecked with the
// rules of platform/lcm/message_rules.hpp), on arbitrary bytes: each message type is tried in turn (the
// fingerprint lets at most one through). Never crashes; a message that decodes is encoded again
// (encodeInto) to the same bytes.
#include <array>
#include <vector>

#include "fuzz_input.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/message_rules.hpp"

namespace {

constexpr std::size_t kMaxBytes = 1 << 21;

/// Decodes `bytes` as a Msg; when that succeeds, its encoding must be `bytes` again. 1 when decoded.
template <typename Msg>
int tryDecode(std::span<const std::uint8_t> bytes) {
  static Msg msg;
  static std::vector<std::uint8_t> buffer(kMaxBytes);
  if (!fidpose::platform::decodeChecked(bytes, kMaxBytes, &msg).ok()) return 0;
  const fidpose::platform::EncodeResult encoded = fidpose::platform::encodeInto(msg, buffer);
  FUZZ_CHECK(encoded.ok());
  FUZZ_CHECK(encoded.size == bytes.size());
  FUZZ_CHECK(std::equal(bytes.begin(), bytes.end(), buffer.begin()));
  return 1;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  const std::span<const std::uint8_t> bytes(data, size);
  const int decoded = tryDecode<pose_t>(bytes) + tryDecode<detections_t>(bytes) + tryDecode<health_t>(bytes) +
                      tryDecode<map_ack_t>(bytes) + tryDecode<image_t>(bytes) +
                      tryDecode<map_upload_t>(bytes);
  FUZZ_CHECK(decoded <= 1);
  return 0;
}
