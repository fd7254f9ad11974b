// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <climits>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "core/status.hpp"
#include "platform/lcm/message_rules.hpp"

namespace fidpose::platform {

/// The outcome of encoding one message.
struct EncodeResult {
  /// kCapacityExceeded when the buffer is too small (nothing usable written), kInvalidArgument when the
  /// message breaks its type's rules (a count field disagreeing with its array, see MessageRules).
  Status status;
  std::size_t size = 0;      ///< bytes written, 0 on failure
  std::size_t required = 0;  ///< bytes the message needs, also set when the buffer was too small

  [[nodiscard]] bool ok() const { return status.ok(); }
};

/// Encodes `msg` (an lcm-gen type of package fidpose), fingerprint first, into the caller's `buffer`
/// with the generated `encode(buf, 0, maxlen)`. Allocates nothing: publish the bytes with
/// `lcm::LCM::publish(channel, data, size)`, not the templated publish that allocates per call.
///
///   FixedEncoder encoder;                                   // at init
///   encoder.init(MessageRules<pose_t>::encodedSize());
///   ...
///   if (encoder.encode(pose).ok()) {                         // every frame
///     lcm.publish(channels.pose, encoder.bytes().data(), static_cast<unsigned>(encoder.bytes().size()));
///   }
template <typename Msg>
EncodeResult encodeInto(const Msg& msg, std::span<std::uint8_t> buffer) {
  EncodeResult result;
  result.status = MessageRules<Msg>::checkEncodable(msg);
  if (!result.status.ok()) return result;
  const int needed = msg.getEncodedSize();
  if (needed <= 0) {
    result.status = Status::failure(StatusCode::kInvalidArgument, "message has no valid encoded size");
    return result;
  }
  result.required = static_cast<std::size_t>(needed);
  if (result.required > buffer.size()) {
    result.status = Status::failure(StatusCode::kCapacityExceeded, "encode buffer too small for the message");
    return result;
  }
  const int written = msg.encode(buffer.data(), 0, needed);
  if (written != needed) {
    result.status = Status::failure(StatusCode::kInvalidArgument, "lcm encode failed");
    return result;
  }
  result.size = result.required;
  return result;
}

/// A byte buffer allocated once at init into which messages are encoded, one at a time.
class FixedEncoder {
 public:
  /// Allocates `capacity` bytes (init-time), replacing any earlier buffer. kInvalidArgument when
  /// `capacity` is 0 or over INT_MAX (LCM's length type).
  Status init(std::size_t capacity) {
    if (capacity == 0 || capacity > static_cast<std::size_t>(INT_MAX)) {
      return Status::failure(StatusCode::kInvalidArgument, "encode buffer capacity outside 1..INT_MAX");
    }
    buffer_ = std::make_unique<std::uint8_t[]>(capacity);
    capacity_ = capacity;
    size_ = 0;
    return Status::success();
  }

  /// Encodes `msg` into the buffer (see encodeInto); on failure bytes() is empty. Never allocates.
  template <typename Msg>
  EncodeResult encode(const Msg& msg) {
    const EncodeResult result = encodeInto(msg, std::span<std::uint8_t>(buffer_.get(), capacity_));
    size_ = result.size;
    return result;
  }

  /// The last message encoded, empty after a failure or before the first encode.
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return {buffer_.get(), size_}; }
  /// Size of the buffer, bytes.
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  std::unique_ptr<std::uint8_t[]> buffer_;
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
};

/// Decodes `bytes` (a received LCM message) into `out`, refusing before any decoding:
///   - more than `max_bytes` (the receiver's configured limit) or INT_MAX bytes: kCapacityExceeded;
///   - fewer than 8 bytes, or a fingerprint that is not Msg's: kParseError;
///   - a length or count field that breaks MessageRules<Msg>::checkWire (kCapacityExceeded for a count
///     over the type's maximum, kParseError otherwise), so decode never sizes a vector from a lie;
/// then, after decoding: kParseError when lcm's decode fails or leaves trailing bytes, or when the result
/// breaks MessageRules<Msg>::checkDecoded. `out` is untouched by a refusal before decoding and holds no
/// meaningful value after a later failure (decode into a scratch message to keep the last good one).
/// Allocation-free for the fixed-layout types; image_t and map_upload_t resize their vectors (no
/// allocation when the vector's capacity already suffices).
template <typename Msg>
Status decodeChecked(std::span<const std::uint8_t> bytes, std::size_t max_bytes, Msg* out) {
  if (bytes.size() > max_bytes || bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    return Status::failure(StatusCode::kCapacityExceeded, "message longer than the configured limit");
  }
  if (bytes.size() < 8) return Status::failure(StatusCode::kParseError, "message shorter than a fingerprint");
  if (lcmWireInt64(bytes.data()) != Msg::getHash()) {
    return Status::failure(StatusCode::kParseError, "message fingerprint is not the expected type's");
  }
  const Status wire = MessageRules<Msg>::checkWire(bytes);
  if (!wire.ok()) return wire;
  const int decoded = out->decode(bytes.data(), 0, static_cast<int>(bytes.size()));
  if (decoded < 0) return Status::failure(StatusCode::kParseError, "message malformed (lcm decode failed)");
  if (static_cast<std::size_t>(decoded) != bytes.size()) {
    return Status::failure(StatusCode::kParseError, "message has trailing bytes");
  }
  return MessageRules<Msg>::checkDecoded(*out);
}

}  // namespace fidpose::platform
