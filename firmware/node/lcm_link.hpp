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
/// thread, map acks the receive thread; each has its own encoder, and lcm_publish is thread-safe.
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

  /// Encodes and publishes; false (counted in publishFailures) when encoding or the transport failed.
  template <typename Msg>
  bool publish(const Msg& msg, platform::FixedEncoder* encoder, const std::string& channel) {
    if (!encoder->encode(msg).ok()) {
      failures_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    return publishBytes(channel, encoder->bytes());
  }
  bool publishBytes(const std::string& channel, std::span<const std::uint8_t> bytes);

  [[nodiscard]] const platform::ChannelNames& channels() const { return channels_; }
  [[nodiscard]] std::uint64_t publishFailures() const { return failures_.load(std::memory_order_relaxed); }
  [[nodiscard]] bool ready() const { return lcm_ != nullptr; }

  platform::FixedEncoder pose_encoder;        ///< processing thread
  platform::FixedEncoder detections_encoder;  ///< processing thread
  platform::FixedEncoder image_encoder;       ///< processing thread
  platform::FixedEncoder health_encoder;      ///< main thread
  platform::FixedEncoder ack_encoder;         ///< receive thread

 private:
  static void onUpload(const void* rbuf, const char* channel, void* user);

  _lcm_t* lcm_ = nullptr;
  platform::ChannelNames channels_;
  UploadHandler upload_handler_ = nullptr;
  void* upload_user_ = nullptr;
  std::atomic<std::uint64_t> failures_{0};
};

}  // namespace fidpose::node
