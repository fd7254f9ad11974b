// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/lcm_image/lcm_image_source.hpp"

#include <lcm/lcm.h>

#include <algorithm>
#include <cstring>

#include "fidpose/image_t.hpp"
#include "platform/clock/monotonic_clock.hpp"

namespace fidpose::platform {
namespace {

constexpr int kMinBuffers = 2;
constexpr int kMaxBuffers = 32;
constexpr int kMaxSide = 1 << 14;
// Messages LCM may queue for the handler beyond the buffers (see open()).
constexpr int kJunkAllowance = 32;

void dispatch(const lcm_recv_buf_t* rbuf, const char* /*channel*/, void* user) {
  static_cast<LcmImageSource*>(user)->onMessage(static_cast<const std::uint8_t*>(rbuf->data),
                                                rbuf->data_size);
}

}  // namespace

LcmImageSource::~LcmImageSource() {
  if (lcm_ != nullptr) {
    if (subscription_ != nullptr) lcm_unsubscribe(lcm_, subscription_);
    lcm_destroy(lcm_);
  }
}

Status LcmImageSource::open(const LcmImageSourceConfig& config) {
  if (lcm_ != nullptr) return Status::failure(StatusCode::kInvalidArgument, "lcm image source opened twice");
  if (config.max_width <= 0 || config.max_height <= 0 || config.max_width > kMaxSide ||
      config.max_height > kMaxSide)
    return Status::failure(StatusCode::kInvalidArgument,
                           "lcm image source: max_width and max_height must be 1..16384");
  if (static_cast<std::int64_t>(config.max_width) * config.max_height > image_t::MAX_BYTES)
    return Status::failure(StatusCode::kInvalidArgument,
                           "lcm image source: max_width x max_height exceeds image_t::MAX_BYTES");
  if (config.buffers < kMinBuffers || config.buffers > kMaxBuffers)
    return Status::failure(StatusCode::kInvalidArgument, "lcm image source: buffers must be 2..32");
  if (config.channel.empty())
    return Status::failure(StatusCode::kInvalidArgument, "lcm image source: empty channel");
  config_ = config;
  fingerprint_ = image_t::getHash();
  const std::size_t slot_bytes =
      static_cast<std::size_t>(config.max_width) * static_cast<std::size_t>(config.max_height);
  slots_.assign(slot_bytes * static_cast<std::size_t>(config.buffers), 0);
  held_.assign(static_cast<std::size_t>(config.buffers), 0);
  ready_.assign(static_cast<std::size_t>(config.buffers), Ready{});
  clearQueues();
  lcm_ = lcm_create(config.lcm_url.empty() ? nullptr : config.lcm_url.c_str());
  if (lcm_ == nullptr)
    return Status::failure(StatusCode::kUnavailable, "lcm image source: lcm_create failed for the url");
  subscription_ = lcm_subscribe(lcm_, config.channel.c_str(), &dispatch, this);
  if (subscription_ == nullptr)
    return Status::failure(StatusCode::kUnavailable, "lcm image source: cannot subscribe to the channel");
  // LCM queues at most this many messages for the handler between acquire() calls; more are dropped by LCM.
  // Room beyond the buffers for junk: a burst of refused messages ahead of a valid frame must not push the
  // frame out of LCM's queue (it then costs the handler a few microseconds each, in acquire()).
  lcm_subscription_set_queue_capacity(subscription_, config.buffers + kJunkAllowance);
  return Status::success();
}

void LcmImageSource::clearQueues() {
  std::fill(held_.begin(), held_.end(), std::uint8_t{0});
  ready_head_ = 0;
  ready_count_ = 0;
  handed_out_ = 0;
}

Status LcmImageSource::start() {
  if (lcm_ == nullptr)
    return Status::failure(StatusCode::kInvalidArgument, "lcm image source started before open");
  clearQueues();
  stats_ = CaptureStats{};
  have_seq_ = false;
  last_refusal_ = nullptr;
  // Drop what LCM queued while stopped.
  state_ = CaptureState::kClosed;
  while (lcm_handle_timeout(lcm_, 0) > 0) {}
  state_ = CaptureState::kStreaming;
  return Status::success();
}

void LcmImageSource::stop() {
  clearQueues();
  state_ = CaptureState::kClosed;
}

void LcmImageSource::onMessage(const std::uint8_t* data, std::size_t size) {
  if (state_ != CaptureState::kStreaming || slots_.empty()) return;
  ImageWire wire;
  const Status s = parseImageWire(std::span<const std::uint8_t>(data, size), fingerprint_, config_.max_width,
                                  config_.max_height, &wire);
  if (!s.ok()) {
    ++stats_.errors;
    ++stats_.refused;
    last_refusal_ = s.detail;
    return;
  }
  int slot = -1;
  for (int i = 0; i < config_.buffers; ++i) {
    if (held_[static_cast<std::size_t>(i)] == 0) {
      slot = i;
      break;
    }
  }
  if (slot < 0 && ready_count_ > 0) {
    // Every slot is queued or held: the oldest frame not yet handed out makes room for the newest.
    slot = ready_[ready_head_].slot;
    ready_head_ = (ready_head_ + 1) % ready_.size();
    --ready_count_;
    ++stats_.source_lost;
  }
  if (slot < 0) {
    ++stats_.source_lost;
    return;
  }
  // Gaps counted in unsigned arithmetic: any int64 sequence from the wire is safe.
  const std::uint64_t step =
      static_cast<std::uint64_t>(wire.frame_seq) - static_cast<std::uint64_t>(last_seq_);
  if (have_seq_ && wire.frame_seq > last_seq_ && step > 1) stats_.source_lost += step - 1;
  have_seq_ = true;
  last_seq_ = wire.frame_seq;

  const std::size_t slot_bytes =
      static_cast<std::size_t>(config_.max_width) * static_cast<std::size_t>(config_.max_height);
  std::uint8_t* dst = slots_.data() + slot_bytes * static_cast<std::size_t>(slot);
  const auto width = static_cast<std::size_t>(wire.width);
  for (int y = 0; y < wire.height; ++y)
    std::memcpy(dst + width * static_cast<std::size_t>(y),
                wire.pixels + static_cast<std::size_t>(wire.stride) * static_cast<std::size_t>(y), width);
  wire.pixels = dst;
  wire.stride = wire.width;
  held_[static_cast<std::size_t>(slot)] = 1;
  ready_[(ready_head_ + ready_count_) % ready_.size()] = Ready{slot, wire};
  ++ready_count_;
}

Status LcmImageSource::acquire(int timeout_ms, CapturedFrame* frame) {
  if (frame == nullptr) return Status::failure(StatusCode::kInvalidArgument, "acquire: null frame");
  if (state_ != CaptureState::kStreaming)
    return Status::failure(StatusCode::kUnavailable, "lcm image source not started");
  if (handed_out_ >= config_.buffers - 1)
    return Status::failure(StatusCode::kCapacityExceeded, "lcm image source: every free buffer is held");
  const std::int64_t deadline_ns = monotonicNs() + std::int64_t{std::max(timeout_ms, 0)} * 1000000;
  while (ready_count_ == 0) {
    int wait_ms = 0;
    if (timeout_ms < 0) {
      wait_ms = 1000;
    } else {
      const std::int64_t left_ns = deadline_ns - monotonicNs();
      wait_ms = left_ns > 0 ? static_cast<int>((left_ns + 999999) / 1000000) : 0;
    }
    const int r = lcm_handle_timeout(lcm_, wait_ms);
    if (r < 0) {
      ++stats_.errors;
      return Status::failure(StatusCode::kIoError, "lcm image source: lcm_handle_timeout failed");
    }
    // A refused message (counted in onMessage) costs nothing more: keep waiting for a valid frame
    // until the deadline, so a flood of junk cannot make the caller back off a frame period per message.
    if (ready_count_ > 0) break;
    if (r == 0 && timeout_ms >= 0 && monotonicNs() >= deadline_ns) {
      ++stats_.timeouts;
      return Status::failure(StatusCode::kTimeout, "lcm image source: no image within the timeout");
    }
  }
  const Ready ready = ready_[ready_head_];
  ready_head_ = (ready_head_ + 1) % ready_.size();
  --ready_count_;
  held_[static_cast<std::size_t>(ready.slot)] = 2;
  ++handed_out_;
  frame->image = ImageView{ready.wire.pixels, ready.wire.width, ready.wire.height, ready.wire.stride};
  frame->t_capture_us = ready.wire.utime;
  frame->t_ready_ns = monotonicNs();
  frame->sequence = static_cast<std::uint64_t>(ready.wire.frame_seq);
  frame->scene_frame = -1;
  frame->slot = ready.slot;
  ++stats_.frames;
  return Status::success();
}

void LcmImageSource::release(int slot) {
  if (slot < 0 || slot >= static_cast<int>(held_.size()) || held_[static_cast<std::size_t>(slot)] != 2)
    return;
  held_[static_cast<std::size_t>(slot)] = 0;
  --handed_out_;
}

Status openLcmImageSource(const LcmImageSourceConfig& config, std::unique_ptr<FrameSource>* source) {
  if (source == nullptr)
    return Status::failure(StatusCode::kInvalidArgument, "openLcmImageSource: null source");
  auto lcm = std::make_unique<LcmImageSource>();
  const Status s = lcm->open(config);
  if (!s.ok()) return s;
  *source = std::move(lcm);
  return Status::success();
}

}  // namespace fidpose::platform
