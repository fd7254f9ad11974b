// SPDX-License-Identifier: Apache-2.0
// The V4L2 capture source (platform/capture/v4l2) through its system-call seam (v4l2_syscalls.hpp),
// against the fake kernel of the unit tests (tests/unit/platform/capture/v4l2/fake_v4l2_device.hpp) with
// the fuzzer choosing, call by call, what the kernel answers: the fake's answer, an errno, or the fake's
// answer with fields overwritten (DQBUF's index, bytesused, flags, sequence and time stamp; the format's
// size, stride, image size and fourcc; REQBUFS' and QUERYBUF's counts, lengths and offsets; poll's
// events). The source is opened, started, asked for frames (each one read whole and released) and
// stopped. It must never crash, read outside a mapping, or hand out a frame outside its buffer.
#include <linux/videodev2.h>
#include <poll.h>

#include <cerrno>
#include <cstring>
#include <memory>

#include "fake_v4l2_device.hpp"
#include "fuzz_input.hpp"
#include "platform/capture/v4l2/v4l2_source.hpp"

namespace {

using fidpose::fuzz::FuzzInput;

constexpr int kErrnos[] = {EINTR, EIO, ENODEV, EINVAL, EAGAIN, EBUSY, ENOMEM, EPIPE};
constexpr int kFrameRequests = 12;

/// The seam: each call takes one choice byte from the input. 0..199 pass the fake's answer through,
/// 200..231 fail with an errno, 232..255 overwrite fields of a successful answer.
class FuzzedKernel final : public fidpose::platform::V4l2Syscalls {
 public:
  FuzzedKernel(fidpose::test::FakeV4l2Device* fake, FuzzInput* in) : fake_(fake), in_(in) {}

  int open(const char* path, int flags) override {
    const int choice = in_->byte();
    if (isFault(choice)) return fault(choice);
    return fake_->open(path, flags);
  }
  int close(int fd) override { return fake_->close(fd); }
  int ioctl(int fd, unsigned long request, void* arg) override {
    const int choice = in_->byte();
    if (isFault(choice)) return fault(choice);
    const int result = fake_->ioctl(fd, request, arg);
    if (result >= 0 && choice >= 232) overwrite(request, arg);
    return result;
  }
  int mmap(std::size_t length, int prot, int flags, int fd, std::int64_t offset, void** addr) override {
    const int choice = in_->byte();
    if (isFault(choice)) return fault(choice);
    return fake_->mmap(length, prot, flags, fd, offset, addr);
  }
  int munmap(void* addr, std::size_t length) override { return fake_->munmap(addr, length); }
  int poll(int fd, short events, int timeout_ms, short* revents) override {
    const int choice = in_->byte();
    if (isFault(choice)) return fault(choice);
    const int result = fake_->poll(fd, events, timeout_ms, revents);
    if (choice >= 232) {
      *revents = static_cast<short>(in_->byte() & (POLLIN | POLLERR | POLLHUP | POLLPRI));
      return in_->range(-1, 1);
    }
    return result;
  }
  std::int64_t monotonicNs() override { return fake_->monotonicNs(); }

 private:
  static bool isFault(int choice) { return choice >= 200 && choice < 232; }
  static int fault(int choice) { return -kErrnos[choice % 8]; }

  void overwrite(unsigned long request, void* arg) {
    if (request == VIDIOC_DQBUF || request == VIDIOC_QUERYBUF) {
      auto* b = static_cast<v4l2_buffer*>(arg);
      const int field = in_->byte();
      if (field & 1) b->index = in_->u32() % 40;
      if (field & 2) b->bytesused = in_->u32();
      if (field & 4) b->flags = in_->u32();
      if (field & 8) b->sequence = in_->u32();
      if (field & 16) b->timestamp.tv_sec = static_cast<std::int32_t>(in_->u32());
      if (field & 32) b->length = in_->u32();
      if (field & 64) b->m.offset = in_->u32();
    } else if (request == VIDIOC_S_FMT || request == VIDIOC_G_FMT || request == VIDIOC_TRY_FMT) {
      v4l2_pix_format& f = static_cast<v4l2_format*>(arg)->fmt.pix;
      const int field = in_->byte();
      if (field & 1) f.width = in_->u32() % 4096;
      if (field & 2) f.height = in_->u32() % 4096;
      if (field & 4) f.bytesperline = in_->u32() % 16384;
      if (field & 8) f.sizeimage = in_->u32();
      if (field & 16) f.pixelformat = in_->u32();
    } else if (request == VIDIOC_REQBUFS) {
      static_cast<v4l2_requestbuffers*>(arg)->count = in_->u32() % 64;
    }
  }

  fidpose::test::FakeV4l2Device* fake_;
  FuzzInput* in_;
};

/// Reads every pixel of `frame` (so that ASan sees a frame reaching outside its buffer).
std::uint64_t touch(const fidpose::platform::CapturedFrame& frame) {
  std::uint64_t sum = 0;
  for (int y = 0; y < frame.image.height; ++y) {
    for (int x = 0; x < frame.image.width; ++x) sum += frame.image.at(x, y);
  }
  return sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  FuzzInput in(data, size);
  static const std::uint32_t kFormats[] = {V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_NV12,
                                           V4L2_PIX_FMT_Y16, V4L2_PIX_FMT_Y10};
  test::FakeV4l2Spec spec = test::fakeSpecFor(kFormats[in.range(0, 4)]);
  spec.sizes = {{32, 24}, {64, 48}};
  spec.max_buffers = in.range(1, 8);
  test::FakeV4l2Device fake(spec);
  FuzzedKernel kernel(&fake, &in);

  platform::V4l2Config config;
  config.device = "/dev/video0";
  config.width = 64;
  config.height = 48;
  config.fps = 30.0;
  config.buffers = in.range(2, 6);
  config.reopen_interval_ms = 10;
  std::unique_ptr<platform::V4l2Source> source;
  if (!platform::openV4l2Source(config, &kernel, &source).ok()) return 0;
  FUZZ_CHECK(source != nullptr);
  if (source->start().ok()) {
    for (int i = 0; i < kFrameRequests && in.remaining() > 0; ++i) {
      platform::CapturedFrame frame;
      if (!source->acquire(in.range(0, 50), &frame).ok()) continue;
      FUZZ_CHECK(frame.image.valid());
      FUZZ_CHECK(touch(frame) <= 255u * static_cast<std::uint64_t>(frame.image.width) *
                                     static_cast<std::uint64_t>(frame.image.height));
      if (in.byte() % 4 != 0) source->release(frame.slot);
    }
    source->stop();
  }
  source.reset();
  FUZZ_CHECK(fake.mappings() == 0);
  return 0;
}
