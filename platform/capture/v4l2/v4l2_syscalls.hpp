// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>

namespace fidpose::platform {

/// The kernel calls the V4L2 source makes, behind one seam so that tests can run the adapter against a fake
/// device. Every call returns a negative errno on failure (never sets `errno` for the caller), like the
/// kernel's own convention; no call allocates.
class V4l2Syscalls {
 public:
  virtual ~V4l2Syscalls() = default;

  /// Opens a device node (`flags` as for open(2)). A file descriptor >= 0, or -errno.
  virtual int open(const char* path, int flags) = 0;
  /// Closes a descriptor. 0 or -errno.
  virtual int close(int fd) = 0;
  /// One ioctl with a pointer argument (a `struct v4l2_*`). >= 0 on success, -errno on failure
  /// (EINTR is retried by the real implementation).
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  /// Maps `length` bytes of the device at `offset` (as for mmap(2) with a null hint). 0 and `*addr` set,
  /// or -errno.
  virtual int mmap(std::size_t length, int prot, int flags, int fd, std::int64_t offset, void** addr) = 0;
  /// Unmaps a mapping made by mmap(). 0 or -errno.
  virtual int munmap(void* addr, std::size_t length) = 0;
  /// Waits up to `timeout_ms` for `events` on one descriptor (as for poll(2) with one pollfd): > 0 with
  /// `*revents` set, 0 on timeout, or -errno.
  virtual int poll(int fd, short events, int timeout_ms, short* revents) = 0;
  /// CLOCK_MONOTONIC in nanoseconds (the clock of V4L2's monotonic buffer time stamps).
  virtual std::int64_t monotonicNs() = 0;
};

/// The seam that forwards to the C library (open, close, ioctl, mmap, munmap, poll, clock_gettime).
/// Stateless; the returned object lives for the whole program.
V4l2Syscalls& realV4l2Syscalls();

}  // namespace fidpose::platform
