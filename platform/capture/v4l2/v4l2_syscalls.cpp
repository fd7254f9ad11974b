// SPDX-License-Identifier: Apache-2.0
#include "platform/capture/v4l2/v4l2_syscalls.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>

#include "platform/clock/monotonic_clock.hpp"

namespace fidpose::platform {
namespace {

class RealV4l2Syscalls final : public V4l2Syscalls {
 public:
  int open(const char* path, int flags) override {
    const int fd = ::open(path, flags);
    return fd >= 0 ? fd : -errno;
  }

  int close(int fd) override { return ::close(fd) == 0 ? 0 : -errno; }

  int ioctl(int fd, unsigned long request, void* arg) override {
    // A signal during a blocking ioctl is not a device failure: try again.
    for (;;) {
      const int result = ::ioctl(fd, request, arg);
      if (result >= 0) {
        return result;
      }
      if (errno != EINTR) {
        return -errno;
      }
    }
  }

  int mmap(std::size_t length, int prot, int flags, int fd, std::int64_t offset, void** addr) override {
    void* mapped = ::mmap(nullptr, length, prot, flags, fd, static_cast<off_t>(offset));
    if (mapped == MAP_FAILED) {
      return -errno;
    }
    *addr = mapped;
    return 0;
  }

  int munmap(void* addr, std::size_t length) override { return ::munmap(addr, length) == 0 ? 0 : -errno; }

  int poll(int fd, short events, int timeout_ms, short* revents) override {
    pollfd entry{};
    entry.fd = fd;
    entry.events = events;
    const int result = ::poll(&entry, 1, timeout_ms);
    if (result < 0) {
      return -errno;
    }
    *revents = entry.revents;
    return result;
  }

  std::int64_t monotonicNs() override { return platform::monotonicNs(); }
};

}  // namespace

V4l2Syscalls& realV4l2Syscalls() {
  static RealV4l2Syscalls real;
  return real;
}

}  // namespace fidpose::platform
