// SPDX-License-Identifier: Apache-2.0
#pragma once

// Frames received as fidpose::image_t on an LCM channel (a hardware-in-the-loop bench's camera), handed
// out as a FrameSource (openLcmImageSource in platform/capture/capture_config.hpp).
//
// - open() creates the LCM instance (lcm_create with the url), subscribes to the channel with the C API
//   (raw bytes, no decode) and allocates `buffers` slots of max_width x max_height bytes.
// - acquire() runs lcm_handle_timeout on the calling (capture) thread until a frame arrives or the
//   timeout passes. Each message is checked on its bytes (parseImageWire: length, fingerprint, sizes
//   within the maxima, stride, byte count, format) and its grey plane copied row by row into a free slot
//   (stride = width). A refused message is counted in stats().refused (and errors), its reason kept in
//   lastRefusal(), and acquire() goes on waiting for a valid frame within the same timeout (a flood of
//   junk costs no frame period); a message that finds every slot held is dropped and counted in
//   stats().source_lost, as are gaps in frame_seq.
// - A frame's t_capture_us is the message's utime (the bench's capture time, meant on this host's
//   CLOCK_MONOTONIC; the node replaces a stamp outside its window), sequence its frame_seq.
// - Messages that come while stopped are discarded. LCM queues up to buffers + 32 messages for the handler
//   (room for a burst of junk ahead of a valid frame); more are dropped by LCM before they are checked.
// LCM's own part: a message of more than one UDP datagram (about 64 kB) is reassembled by LCM's receive
// thread in a buffer it allocates per message (measured; one-datagram messages allocate nothing), and
// the kernel's receive buffer (net.core.rmem_max, which LCM warns about) must hold a whole image, or
// images are lost before LCM sees them (gaps in frame_seq, counted in stats().source_lost).

#include <cstdint>
#include <vector>

#include "platform/capture/capture_config.hpp"
#include "platform/capture/frame_source.hpp"
#include "platform/capture/lcm_image/image_wire.hpp"

struct _lcm_t;
struct _lcm_recv_buf_t;
struct _lcm_subscription_t;

namespace fidpose::platform {

/// The LCM image FrameSource; see the file comment. Build it with openLcmImageSource().
class LcmImageSource final : public FrameSource {
 public:
  LcmImageSource() = default;
  LcmImageSource(const LcmImageSource&) = delete;
  LcmImageSource& operator=(const LcmImageSource&) = delete;
  ~LcmImageSource() override;

  /// Checks the config, creates the LCM instance, subscribes and allocates the slots. kInvalidArgument
  /// for sizes or buffer counts out of range, kUnavailable when LCM cannot be created with the url.
  Status open(const LcmImageSourceConfig& config);

  Status start() override;
  void stop() override;
  Status acquire(int timeout_ms, CapturedFrame* frame) override;
  void release(int slot) override;

  [[nodiscard]] CaptureState state() const override { return state_; }
  [[nodiscard]] const CaptureStats& stats() const override { return stats_; }
  /// The largest accepted width (frames may be smaller; each frame's view has its own size).
  [[nodiscard]] int width() const override { return config_.max_width; }
  /// The largest accepted height.
  [[nodiscard]] int height() const override { return config_.max_height; }
  [[nodiscard]] int bufferCount() const override { return config_.buffers; }
  /// 0: the sender sets the pace.
  [[nodiscard]] double frameRate() const override { return 0.0; }
  [[nodiscard]] const char* name() const override { return "lcm"; }

  /// Why the last refused message was refused (static storage), or null.
  [[nodiscard]] const char* lastRefusal() const { return last_refusal_; }

  /// Takes one encoded message as if received: checks it and copies it into a free slot. Called by LCM's
  /// dispatch inside acquire(); public so the checks can be exercised without a network.
  void onMessage(const std::uint8_t* data, std::size_t size);

 private:
  struct Ready {
    int slot = -1;
    ImageWire wire;  ///< pixels points at the slot's copy
  };

  void clearQueues();

  LcmImageSourceConfig config_;
  _lcm_t* lcm_ = nullptr;
  _lcm_subscription_t* subscription_ = nullptr;
  std::int64_t fingerprint_ = 0;
  std::vector<std::uint8_t> slots_;  ///< buffers x max_width x max_height bytes
  std::vector<std::uint8_t> held_;   ///< per slot: 0 free, 1 queued, 2 handed out
  std::vector<Ready> ready_;         ///< ring of received frames not yet handed out
  std::size_t ready_head_ = 0;
  std::size_t ready_count_ = 0;
  int handed_out_ = 0;
  const char* last_refusal_ = nullptr;
  bool have_seq_ = false;
  std::int64_t last_seq_ = 0;
  CaptureState state_ = CaptureState::kClosed;
  CaptureStats stats_;
};

}  // namespace fidpose::platform
