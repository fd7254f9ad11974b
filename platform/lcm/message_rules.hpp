// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/status.hpp"
#include "fidpose/detections_t.hpp"
#include "fidpose/health_t.hpp"
#include "fidpose/image_t.hpp"
#include "fidpose/map_ack_t.hpp"
#include "fidpose/map_upload_t.hpp"
#include "fidpose/pose_t.hpp"

namespace fidpose::platform {

/// The checks fixed_encoder.hpp applies around lcm-gen's encode and decode, one specialisation per
/// top-level message type of package fidpose (the primary template has no definition, so a type without
/// rules does not compile). Each specialisation has:
///
///   static Status checkEncodable(const Msg&);              // before encode: count fields agree with the
///                                                           // arrays (lcm-gen's encode reads `count`
///                                                           // elements whatever the vector holds)
///   static Status checkWire(std::span<const uint8_t>);     // before decode, fingerprint already matched:
///                                                           // the length and the count fields of the bytes
///   static Status checkDecoded(const Msg&);                // after decode: the field rules of the .lcm file
///
/// Fixed-layout types (every field of fixed size) also have `static std::size_t encodedSize()`, their one
/// encoded length in bytes (fingerprint included), for sizing buffers at init.
template <typename Msg>
struct MessageRules;

/// The big-endian int32 at `p` (LCM's wire order).
inline std::int32_t lcmWireInt32(const std::uint8_t* p) {
  const std::uint32_t u = (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
                          (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
  return static_cast<std::int32_t>(u);
}

/// The big-endian int64 at `p` (LCM's wire order; the first 8 bytes of a message are its fingerprint).
inline std::int64_t lcmWireInt64(const std::uint8_t* p) {
  const std::uint64_t hi = static_cast<std::uint32_t>(lcmWireInt32(p));
  const std::uint64_t lo = static_cast<std::uint32_t>(lcmWireInt32(p + 4));
  return static_cast<std::int64_t>((hi << 32) | lo);
}

template <>
struct MessageRules<pose_t> {
  static std::size_t encodedSize();
  static Status checkEncodable(const pose_t&) { return Status::success(); }
  static Status checkWire(std::span<const std::uint8_t> bytes);
  /// status is one of pose_t's STATUS_* constants.
  static Status checkDecoded(const pose_t& msg);
};

template <>
struct MessageRules<detections_t> {
  static std::size_t encodedSize();
  /// num_markers in 0..MAX_MARKERS, num_dropped >= 0.
  static Status checkEncodable(const detections_t& msg);
  static Status checkWire(std::span<const std::uint8_t> bytes);
  /// As checkEncodable.
  static Status checkDecoded(const detections_t& msg) { return checkEncodable(msg); }
};

template <>
struct MessageRules<health_t> {
  static std::size_t encodedSize();
  static Status checkEncodable(const health_t&) { return Status::success(); }
  static Status checkWire(std::span<const std::uint8_t> bytes);
  static Status checkDecoded(const health_t&) { return Status::success(); }
};

template <>
struct MessageRules<map_ack_t> {
  static std::size_t encodedSize();
  /// As checkDecoded, failing with kInvalidArgument.
  static Status checkEncodable(const map_ack_t& msg);
  static Status checkWire(std::span<const std::uint8_t> bytes);
  /// accepted is 0 or 1 and reason_text holds a NUL.
  static Status checkDecoded(const map_ack_t& msg);
};

template <>
struct MessageRules<image_t> {
  /// 0 <= num_bytes <= MAX_BYTES and data holds at least num_bytes bytes.
  static Status checkEncodable(const image_t& msg);
  /// The length is the fixed fields plus num_bytes exactly; num_bytes in 0..MAX_BYTES.
  static Status checkWire(std::span<const std::uint8_t> bytes);
  /// width, height > 0, stride >= width, num_bytes == stride * height, a known pixel_format, scale >= 1.
  static Status checkDecoded(const image_t& msg);
};

template <>
struct MessageRules<map_upload_t> {
  /// 0 <= num_markers <= MAX_MARKERS and markers holds at least num_markers markers.
  static Status checkEncodable(const map_upload_t& msg);
  /// The length is the fixed fields plus num_markers markers exactly; num_markers in 0..MAX_MARKERS.
  static Status checkWire(std::span<const std::uint8_t> bytes);
  static Status checkDecoded(const map_upload_t&) { return Status::success(); }
};

/// Encoded length of an image_t with `num_bytes` pixel bytes, fingerprint included (for sizing buffers).
std::size_t imageEncodedSize(std::size_t num_bytes);

/// Encoded length of a map_upload_t with `num_markers` markers, fingerprint included.
std::size_t mapUploadEncodedSize(std::size_t num_markers);

}  // namespace fidpose::platform
