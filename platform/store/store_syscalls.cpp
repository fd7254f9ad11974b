// SPDX-License-Identifier: Apache-2.0
#include "platform/store/store_syscalls.hpp"

#include <cerrno>
#include <cstdio>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fidpose::platform {
namespace {

int orErrno(int result) { return result >= 0 ? result : -errno; }

class RealStoreSyscalls final : public StoreSyscalls {
 public:
  int open(const char* path, int flags, unsigned mode) override {
    return orErrno(::open(path, flags, static_cast<mode_t>(mode)));
  }
  long write(int fd, const void* data, std::size_t size) override {
    const ssize_t n = ::write(fd, data, size);
    return n >= 0 ? static_cast<long>(n) : -errno;
  }
  long read(int fd, void* data, std::size_t size) override {
    const ssize_t n = ::read(fd, data, size);
    return n >= 0 ? static_cast<long>(n) : -errno;
  }
  int fsync(int fd) override { return orErrno(::fsync(fd)); }
  int close(int fd) override { return orErrno(::close(fd)); }
  int rename(const char* from, const char* to) override { return orErrno(::rename(from, to)); }
  int unlink(const char* path) override { return orErrno(::unlink(path)); }
  int mkdir(const char* path, unsigned mode) override {
    return orErrno(::mkdir(path, static_cast<mode_t>(mode)));
  }
};

}  // namespace

StoreSyscalls& realStoreSyscalls() {
  static RealStoreSyscalls real;
  return real;
}

}  // namespace fidpose::platform
