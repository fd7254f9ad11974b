// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "core/status.hpp"
#include "platform/lcm/channels.hpp"
#include "platform/lcm/fixed_encoder.hpp"

struct _lcm_t;

namespace fidpose::node {

/// The node's LCM transport through LCM's C API: each message type is encoded into its own buffer sized
/// at init and published as raw bytes with lcm_publish (lcm-cpp's templated publish allocates per call).
/// Which thread publishes what: pose, detections and images the processing thread, health the main
/// thread, map acks the receive thread; each has its own encoder.
///
/// Two LCM instances on the same URL: the processing (real-time) thread publishes through one of its
/// own (Lane::kProcessing), which no other thread touches, so that it never waits on LCM's transmit
/// lock (a plain mutex, without priority inheritance) held by a lower-priority thread; the main and
/// receive threads share the other (Lane::kShared), which also receives. A memq:// URL is one queue per
/// instance, so there the two lanes share one instance.
class LcmLink {
 public:
  /// Receives the raw bytes of a message on the map upload channel (receive thread).
  using UploadHandler = void (*)(std::span<const std::uint8_t> bytes, void* user);

  LcmLink() = default;
  ~LcmLink();
  LcmLink(const LcmLink&) = delete;
  LcmLink& operator=(const LcmLink&) = delete;

  /// Opens the LCM provider `url`, sets the channel names and allocates the encoders (images up to
  /// `max_image_bytes` pixel bytes). On failure `error` names the URL.
  Status init(const std::string& url, const platform::ChannelNames& channels, std::size_t max_image_bytes,
              std::string* error);
  /// Subscribes `handler` to the map upload channel; LCM keeps at most `queue_messages` (>= 1) received
  /// uploads waiting for handle() and drops the ones over that.
  Status subscribeMapUploads(UploadHandler handler, void* user, int queue_messages);
  /// Dispatches received messages for up to `timeout_ms` (the receive thread's loop): >0 handled, 0
  /// timeout, <0 error.
  int handle(int timeout_ms);

  /// Which LCM instance a message goes out on: kProcessing only from the processing thread.
  enum class Lane { kProcessing, kShared };

  /// Encodes and publishes; false (counted in publishFailures) when encoding or the transport failed.
  template <typename Msg>
  bool publish(const Msg& msg, platform::FixedEncoder* encoder, const std::string& channel, Lane lane) {
    if (!encoder->encode(msg).ok()) {
      failures_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    return publishBytes(channel, encoder->bytes(), lane);
  }
  bool publishBytes(const std::string& channel, std::span<const std::uint8_t> bytes, Lane lane);

  [[nodiscard]] const platform::ChannelNames& channels() const { return channels_; }
  [[nodiscard]] std::uint64_t publishFailures() const { return failures_.load(std::memory_order_relaxed); }
  [[nodiscard]] bool ready() const { return lcm_ != nullptr; }
  /// True when the processing lane is an LCM instance of its own (every URL but memq://).
  [[nodiscard]] bool lanesSeparate() const { return processing_lcm_ != nullptr && processing_lcm_ != lcm_; }

  platform::FixedEncoder pose_encoder;        ///< processing thread
  platform::FixedEncoder detections_encoder;  ///< processing thread
  platform::FixedEncoder image_encoder;       ///< processing thread
  platform::FixedEncoder health_encoder;      ///< main thread
  platform::FixedEncoder ack_encoder;         ///< receive thread

 private:
  static void onUpload(const void* rbuf, const char* channel, void* user);

  void close();

  _lcm_t* lcm_ = nullptr;             ///< the shared lane; receives too
  _lcm_t* processing_lcm_ = nullptr;  ///< the processing lane (== lcm_ for memq://)
  platform::ChannelNames channels_;
  UploadHandler upload_handler_ = nullptr;
  void* upload_user_ = nullptr;
  std::atomic<std::uint64_t> failures_{0};
};

}  // namespace fidpose::node
