// SPDX-License-Identifier: Apache-2.0
// The libcamera capture (openLibcameraSource, platform/capture/capture_config.hpp), for libcamera 0.0.3.
//
// open(): CameraManager, the camera by id (or the first), one stream of role Viewfinder set to a grey
// or YUV format (grey_format.hpp), validate() and configure(), a FrameBufferAllocator, each buffer's
// first plane mapped once, one request per buffer, and for packed 4:2:2 a Y plane per buffer.
// start(): the camera started with the frame duration of `fps`, every request queued. Completed
// requests are pushed by libcamera's thread into a fixed ring that acquire() waits on (condition
// variable, timeout); release() reuses the request and queues it again.
//
// A disconnected camera (libcamera's `disconnected` signal, an unplugged USB camera) turns the source
// kReopening, and acquire() returns kUnavailable. Once no frame is held, the camera is given up (requests,
// maps, buffers, the camera itself). Later acquire() calls, no more often than reopen_interval_ms, ask the
// camera manager (which follows hot-plug) for the camera with the same id. When it is there, the same
// stream is configured again and started (stats().reopens); the frame sequence keeps increasing across
// reopens. A camera that comes back unable to give the same size, or refusing the stream, puts the source
// in kFailed.
// A reopen allocates (libcamera's requests and buffers); the frames between reopens do not.
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <libcamera/libcamera.h>

#include "platform/capture/capture_config.hpp"
#include "platform/capture/libcamera/grey_format.hpp"
#include "platform/capture/libcamera/libcamera_config_rules.hpp"
#include "platform/clock/monotonic_clock.hpp"

namespace fidpose::platform {
namespace {

constexpr int kMaxBuffers = 32;

struct MappedBuffer {
  libcamera::FrameBuffer* buffer = nullptr;
  std::unique_ptr<libcamera::Request> request;
  void* map = nullptr;  ///< mmap of the first plane's fd from offset 0 to offset + length
  std::size_t map_bytes = 0;
  const std::uint8_t* plane = nullptr;  ///< the first plane
  std::vector<std::uint8_t> y;          ///< packed formats: the extracted Y plane
  bool held = false;
};

class LibcameraSource final : public FrameSource {
 public:
  ~LibcameraSource() override { close(); }

  Status open(const LibcameraConfig& config) {
    config_ = config;
    manager_ = std::make_unique<libcamera::CameraManager>();
    if (manager_->start() != 0)
      return Status::failure(StatusCode::kUnavailable, "libcamera: CameraManager::start failed");
    manager_started_ = true;
    const std::vector<std::shared_ptr<libcamera::Camera>> cameras = manager_->cameras();
    if (cameras.empty()) return Status::failure(StatusCode::kUnavailable, "libcamera: no camera found");
    camera_ = config.camera_id.empty() ? cameras.front() : manager_->get(config.camera_id);
    if (!camera_)
      return Status::failure(StatusCode::kNotFound, "libcamera: no camera with the configured camera_id");
    camera_id_ = camera_->id();
    const Status s = setUpCamera();
    if (s.ok()) {
      opened_width_ = width_;
      opened_height_ = height_;
    }
    return s;
  }

  Status start() override {
    if (state_ == CaptureState::kFailed) return Status::failure(StatusCode::kUnavailable, failure_);
    if (state_ == CaptureState::kStreaming) return Status::success();
    if (state_ == CaptureState::kReopening || !camera_ || disconnected_) {
      // The camera went away before or while stopped: try it now, then keep trying from acquire().
      if (camera_) tearDownCamera();
      state_ = CaptureState::kReopening;
      last_attempt_ns_ = monotonicNs() - reopenIntervalNs();
      return reopenWhenDue(0);
    }
    if (buffers_.empty())
      return Status::failure(StatusCode::kInvalidArgument, "libcamera source started before open");
    stats_ = CaptureStats{};
    const Status s = startCamera();
    if (s.ok()) state_ = CaptureState::kStreaming;
    return s;
  }

  void stop() override {
    if (camera_) stopCamera();
    if (state_ == CaptureState::kStreaming) state_ = CaptureState::kClosed;
  }

  Status acquire(int timeout_ms, CapturedFrame* frame) override {
    if (frame == nullptr) return Status::failure(StatusCode::kInvalidArgument, "acquire: null frame");
    if (state_ == CaptureState::kFailed) return Status::failure(StatusCode::kUnavailable, failure_);
    if (state_ == CaptureState::kStreaming && disconnected_) return cameraLost(timeout_ms);
    if (state_ == CaptureState::kReopening) {
      const Status s = reopenWhenDue(timeout_ms);
      if (!s.ok()) return s;
    }
    if (state_ != CaptureState::kStreaming)
      return Status::failure(StatusCode::kUnavailable, "libcamera source not started");
    int held = 0;
    for (const MappedBuffer& b : buffers_) held += b.held ? 1 : 0;
    if (held >= static_cast<int>(buffers_.size()) - 1)
      return Status::failure(StatusCode::kCapacityExceeded, "libcamera source: every free buffer is held");
    std::size_t index = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto ready = [this] { return ring_count_ > 0 || disconnected_; };
      if (timeout_ms < 0) {
        cv_.wait(lock, ready);
      } else if (!cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), ready)) {
        ++stats_.timeouts;
        return Status::failure(StatusCode::kTimeout, "libcamera: no frame within the timeout");
      }
      if (ring_count_ == 0) {
        lock.unlock();
        return cameraLost(0);
      }
      index = ring_[ring_head_];
      ring_head_ = (ring_head_ + 1) % ring_.size();
      --ring_count_;
    }
    MappedBuffer& b = buffers_[index];
    const libcamera::FrameMetadata& meta = b.buffer->metadata();
    if (b.request->status() != libcamera::Request::RequestComplete ||
        meta.status != libcamera::FrameMetadata::FrameSuccess) {
      ++stats_.errors;
      requeue(b);
      return Status::failure(StatusCode::kIoError, "libcamera: a frame completed with an error (skipped)");
    }
    if (have_seq_ && meta.sequence > last_seq_ + 1) stats_.source_lost += meta.sequence - last_seq_ - 1;
    have_seq_ = true;
    last_seq_ = meta.sequence;
    if (format_.layout == GreyLayout::kPlane) {
      frame->image = ImageView{b.plane, width_, height_, stride_};
    } else {
      extractPackedY(b.plane, width_, height_, stride_, format_.layout, b.y.data());
      frame->image = ImageView{b.y.data(), width_, height_, width_};
    }
    b.held = true;
    frame->t_capture_us = static_cast<std::int64_t>(meta.timestamp / 1000);
    frame->t_ready_ns = monotonicNs();
    // The camera's counter restarts after a reopen; sequence_base_ keeps ours increasing.
    frame->sequence = sequence_base_ + meta.sequence;
    next_sequence_ = frame->sequence + 1;
    frame->scene_frame = -1;
    frame->slot = static_cast<int>(index);
    ++stats_.frames;
    return Status::success();
  }

  void release(int slot) override {
    if (slot < 0 || slot >= static_cast<int>(buffers_.size())) return;
    MappedBuffer& b = buffers_[static_cast<std::size_t>(slot)];
    if (!b.held) return;
    b.held = false;
    if (running_ && !disconnected_) requeue(b);
  }

  [[nodiscard]] CaptureState state() const override { return state_; }
  [[nodiscard]] const CaptureStats& stats() const override { return stats_; }
  [[nodiscard]] int width() const override { return width_; }
  [[nodiscard]] int height() const override { return height_; }
  [[nodiscard]] int bufferCount() const override { return static_cast<int>(buffers_.size()); }
  [[nodiscard]] double frameRate() const override { return config_.fps; }
  [[nodiscard]] const char* name() const override { return "libcamera"; }

 private:
  /// Acquires camera_ and configures its stream, buffers and requests (open() and every reopen).
  Status setUpCamera() {
    disconnected_ = false;
    if (camera_->acquire() != 0) {
      camera_.reset();
      return Status::failure(StatusCode::kUnavailable, "libcamera: the camera is in use by another process");
    }
    acquired_ = true;

    camera_config_ = camera_->generateConfiguration({libcamera::StreamRole::Viewfinder});
    if (!camera_config_ || camera_config_->size() != 1)
      return Status::failure(StatusCode::kUnavailable, "libcamera: the camera gives no viewfinder stream");
    libcamera::StreamConfiguration& stream_config = camera_config_->at(0);
    std::vector<std::uint32_t> offered;
    for (const libcamera::PixelFormat& f : stream_config.formats().pixelformats())
      offered.push_back(f.fourcc());
    Status s = chooseGreyFormat(offered, config_.pixel_format, &format_);
    if (!s.ok()) return s;
    stream_config.pixelFormat = libcamera::PixelFormat(format_.fourcc);
    stream_config.size =
        libcamera::Size(static_cast<unsigned>(config_.width), static_cast<unsigned>(config_.height));
    stream_config.bufferCount = static_cast<unsigned>(config_.buffers);
    if (camera_config_->validate() == libcamera::CameraConfiguration::Invalid)
      return Status::failure(StatusCode::kRefused, "libcamera: the camera refuses the stream configuration");
    // validate() may have adjusted format, size, stride or buffer count: the checks below use its values.
    format_ = greyFormatOf(stream_config.pixelFormat.fourcc());
    if (format_.layout == GreyLayout::kRefused)
      return Status::failure(StatusCode::kRefused,
                             "libcamera: the camera adjusted the stream to a format without grey");
    if (camera_->configure(camera_config_.get()) != 0)
      return Status::failure(StatusCode::kIoError, "libcamera: Camera::configure failed");
    stream_ = stream_config.stream();
    width_ = static_cast<int>(stream_config.size.width);
    height_ = static_cast<int>(stream_config.size.height);
    stride_ = static_cast<int>(stream_config.stride);

    allocator_ = std::make_unique<libcamera::FrameBufferAllocator>(camera_);
    if (allocator_->allocate(stream_) < 0)
      return Status::failure(StatusCode::kIoError, "libcamera: cannot allocate frame buffers");
    const auto& buffers = allocator_->buffers(stream_);
    if (buffers.size() < 2 || buffers.size() > kMaxBuffers)
      return Status::failure(StatusCode::kRefused,
                             "libcamera: the camera gives fewer than 2 or more than 32 buffers");
    buffers_.resize(buffers.size());
    for (std::size_t i = 0; i < buffers.size(); ++i) {
      MappedBuffer& b = buffers_[i];
      b.buffer = buffers[i].get();
      if (b.buffer->planes().empty())
        return Status::failure(StatusCode::kIoError, "libcamera: a buffer without planes");
      const libcamera::FrameBuffer::Plane& plane = b.buffer->planes().front();
      if (plane.offset == libcamera::FrameBuffer::Plane::kInvalidOffset)
        return Status::failure(StatusCode::kIoError, "libcamera: a buffer plane without an offset");
      s = checkNegotiatedStream(format_.fourcc, width_, height_, stride_, plane.length);
      if (!s.ok()) return s;
      b.map_bytes = static_cast<std::size_t>(plane.offset) + plane.length;
      b.map = mmap(nullptr, b.map_bytes, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
      if (b.map == MAP_FAILED) {
        b.map = nullptr;
        return Status::failure(StatusCode::kIoError, "libcamera: cannot mmap a frame buffer");
      }
      b.plane = static_cast<const std::uint8_t*>(b.map) + plane.offset;
      if (format_.layout != GreyLayout::kPlane)
        b.y.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0);
      b.request = camera_->createRequest(i);
      if (!b.request || b.request->addBuffer(stream_, b.buffer) != 0)
        return Status::failure(StatusCode::kIoError, "libcamera: cannot create a request for a buffer");
    }
    camera_->requestCompleted.connect(this, &LibcameraSource::onRequestCompleted);
    camera_->disconnected.connect(this, &LibcameraSource::onDisconnected);
    signals_connected_ = true;
    return Status::success();
  }

  /// Starts the configured camera and queues every request (start() and every reopen).
  Status startCamera() {
    libcamera::ControlList controls(libcamera::controls::controls);
    const std::int64_t d_us = frameDurationUs(config_.fps);
    if (d_us > 0) controls.set(libcamera::controls::FrameDurationLimits, {d_us, d_us});
    if (config_.sharpness >= 0.0)
      controls.set(libcamera::controls::Sharpness, static_cast<float>(config_.sharpness));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ring_count_ = 0;
      ring_head_ = 0;
    }
    if (camera_->start(&controls) != 0)
      return Status::failure(StatusCode::kIoError, "libcamera: Camera::start failed");
    have_seq_ = false;
    running_ = true;
    for (MappedBuffer& b : buffers_) {
      b.held = false;
      b.request->reuse(libcamera::Request::ReuseBuffers);
      if (camera_->queueRequest(b.request.get()) != 0) {
        stopCamera();
        return Status::failure(StatusCode::kIoError, "libcamera: cannot queue a request");
      }
    }
    return Status::success();
  }

  /// Stops the camera (every queued request completes as cancelled) and empties the ring.
  void stopCamera() {
    if (running_) {
      running_ = false;
      camera_->stop();  // completes every queued request as cancelled before returning
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ring_count_ = 0;
    ring_head_ = 0;
    for (MappedBuffer& b : buffers_) b.held = false;
  }

  std::int64_t reopenIntervalNs() const {
    return static_cast<std::int64_t>(config_.reopen_interval_ms) * 1000000;
  }

  /// The camera went away: once no frame is held, gives it up and turns kReopening.
  Status cameraLost(int timeout_ms) {
    bool held = false;
    for (const MappedBuffer& b : buffers_) held = held || b.held;
    if (held) {
      // Frames still point into the buffers' maps; wait as a frame wait would, so a caller does not spin.
      if (timeout_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
      return Status::failure(
          StatusCode::kUnavailable,
          "libcamera: the camera was disconnected; waiting for held frames before reopening");
    }
    tearDownCamera();
    state_ = CaptureState::kReopening;
    last_attempt_ns_ = monotonicNs();
    return Status::failure(StatusCode::kUnavailable, "libcamera: the camera was disconnected; reopening");
  }

  /// Tries the camera again when an attempt is due; waits (up to the timeout) otherwise.
  Status reopenWhenDue(int timeout_ms) {
    const std::int64_t due_ns = last_attempt_ns_ + reopenIntervalNs();
    std::int64_t now_ns = monotonicNs();
    if (now_ns < due_ns) {
      const std::int64_t until_due_ms = (due_ns - now_ns + 999999) / 1000000;
      const std::int64_t wait_ms =
          timeout_ms < 0 ? until_due_ms : std::min<std::int64_t>(timeout_ms, until_due_ms);
      if (wait_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
      now_ns = monotonicNs();
      if (now_ns < due_ns)
        return Status::failure(StatusCode::kUnavailable,
                               "libcamera: the camera was disconnected; waiting to reopen it");
    }
    last_attempt_ns_ = now_ns;
    camera_ = manager_->get(camera_id_);
    if (!camera_)
      return Status::failure(StatusCode::kUnavailable,
                             "libcamera: the camera was disconnected and is not back yet");
    Status s = setUpCamera();
    // The pipeline was sized for the frames first negotiated; the grey format may differ (the Y plane is
    // what is handed out).
    if (s.ok() && (width_ != opened_width_ || height_ != opened_height_)) {
      s = Status::failure(StatusCode::kRefused,
                          "libcamera: the camera came back unable to give the size it had");
    }
    if (s.ok()) s = startCamera();
    if (!s.ok()) {
      tearDownCamera();
      if (s.code == StatusCode::kRefused) {
        state_ = CaptureState::kFailed;
        failure_ = s.detail;
        return Status::failure(StatusCode::kUnavailable, failure_);
      }
      state_ = CaptureState::kReopening;
      return Status::failure(StatusCode::kUnavailable, s.detail);
    }
    ++stats_.reopens;
    sequence_base_ = next_sequence_;
    state_ = CaptureState::kStreaming;
    return Status::success();
  }

  void requeue(MappedBuffer& b) {
    b.request->reuse(libcamera::Request::ReuseBuffers);
    if (camera_->queueRequest(b.request.get()) != 0) ++stats_.errors;
  }

  // libcamera's thread.
  void onRequestCompleted(libcamera::Request* request) {
    if (request->status() == libcamera::Request::RequestCancelled) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (ring_count_ == ring_.size()) return;  // cannot happen: one entry per buffer
      ring_[(ring_head_ + ring_count_) % ring_.size()] = static_cast<std::size_t>(request->cookie());
      ++ring_count_;
    }
    cv_.notify_one();
  }

  void onDisconnected() {
    disconnected_ = true;
    cv_.notify_one();
  }

  /// Gives the camera up: stopped, requests, maps and buffers freed, released (close() and a disconnect).
  void tearDownCamera() {
    if (camera_) stopCamera();
    if (camera_ && signals_connected_) {
      camera_->requestCompleted.disconnect(this);
      camera_->disconnected.disconnect(this);
    }
    signals_connected_ = false;
    for (MappedBuffer& b : buffers_) {
      b.request.reset();
      if (b.map != nullptr) munmap(b.map, b.map_bytes);
      b.map = nullptr;
    }
    buffers_.clear();
    if (allocator_ && stream_ != nullptr) allocator_->free(stream_);
    allocator_.reset();
    camera_config_.reset();
    if (camera_ && acquired_) camera_->release();
    acquired_ = false;
    camera_.reset();
    stream_ = nullptr;
  }

  void close() {
    tearDownCamera();
    if (manager_ && manager_started_) manager_->stop();
    manager_started_ = false;
    manager_.reset();
  }

  LibcameraConfig config_;
  std::unique_ptr<libcamera::CameraManager> manager_;
  bool manager_started_ = false;
  std::shared_ptr<libcamera::Camera> camera_;
  std::string camera_id_;  ///< the camera opened first, asked for again on every reopen
  bool acquired_ = false;
  bool signals_connected_ = false;
  std::unique_ptr<libcamera::CameraConfiguration> camera_config_;
  libcamera::Stream* stream_ = nullptr;
  std::unique_ptr<libcamera::FrameBufferAllocator> allocator_;
  std::vector<MappedBuffer> buffers_;
  GreyFormat format_;
  int width_ = 0;
  int height_ = 0;
  int stride_ = 0;
  bool running_ = false;
  std::atomic<bool> disconnected_{false};
  CaptureState state_ = CaptureState::kClosed;
  CaptureStats stats_;
  bool have_seq_ = false;
  unsigned int last_seq_ = 0;
  std::uint64_t sequence_base_ = 0;  ///< added to the camera's counter (which restarts after a reopen)
  std::uint64_t next_sequence_ = 0;
  std::int64_t last_attempt_ns_ = 0;  ///< CLOCK_MONOTONIC of the last reopen attempt
  const char* failure_ = nullptr;     ///< why the source is kFailed (static storage)
  // The size open() negotiated; a reopen must give the same.
  int opened_width_ = 0;
  int opened_height_ = 0;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::array<std::size_t, kMaxBuffers> ring_{};  ///< completed buffer indices, oldest at ring_head_
  std::size_t ring_head_ = 0;
  std::size_t ring_count_ = 0;
};

}  // namespace

Status openLibcameraSource(const LibcameraConfig& config, std::unique_ptr<FrameSource>* source) {
  if (source == nullptr)
    return Status::failure(StatusCode::kInvalidArgument, "openLibcameraSource: null source");
  const Status valid = validateLibcameraConfig(config);
  if (!valid.ok()) return valid;
  auto camera = std::make_unique<LibcameraSource>();
  const Status s = camera->open(config);
  if (!s.ok()) return s;
  *source = std::move(camera);
  return Status::success();
}

}  // namespace fidpose::platform
