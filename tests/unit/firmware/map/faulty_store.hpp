// SPDX-License-Identifier: Apache-2.0
#pragma once

// A file system seam (platform/store/store_syscalls.hpp) that forwards to the real calls and fails the ones
// a test names, as a failing disk would: ENOSPC on write, EIO on fsync of a file or of a directory, EROFS
// for everything that modifies (a file system remounted read-only), EIO on read.
#include <cerrno>
#include <set>

#include <fcntl.h>

#include "platform/store/store_syscalls.hpp"

namespace fidpose::test {

class FaultyStoreSyscalls final : public platform::StoreSyscalls {
 public:
  enum class Op { kOpenWrite, kOpenDir, kWrite, kRead, kFsyncFile, kFsyncDir, kRename, kUnlink, kMkdir };

  /// From the `skip`+1-th call of `op` on, `times` calls (-1: all) fail with `error_number`.
  void failOn(Op op, int error_number, int skip = 0, int times = -1) {
    op_ = op;
    error_ = error_number;
    skip_ = skip;
    times_ = times;
    armed_ = true;
  }
  /// Every call that modifies the file system fails with EROFS.
  void readOnly(bool on) { read_only_ = on; }
  void clear() {
    armed_ = false;
    read_only_ = false;
  }
  /// Calls failed so far.
  [[nodiscard]] int failures() const { return failures_; }

  int open(const char* path, int flags, unsigned mode) override {
    const bool writing = (flags & (O_WRONLY | O_RDWR | O_CREAT | O_TRUNC)) != 0;
    if (writing && (read_only_ || fault(Op::kOpenWrite))) return fail(read_only_ ? EROFS : error_);
    if ((flags & O_DIRECTORY) != 0 && fault(Op::kOpenDir)) return fail(error_);
    const int fd = real().open(path, flags, mode);
    if (fd >= 0 && (flags & O_DIRECTORY) != 0) directories_.insert(fd);
    return fd;
  }
  long write(int fd, const void* data, std::size_t size) override {
    if (!fault(Op::kWrite)) return real().write(fd, data, size);
    // A full disk takes part of the bytes first, then refuses: the short write is retried and fails.
    if (error_ == ENOSPC && size > 1 && !partial_done_) {
      partial_done_ = true;
      return real().write(fd, data, size / 2);
    }
    return fail(error_);
  }
  long read(int fd, void* data, std::size_t size) override {
    if (fault(Op::kRead)) return fail(error_);
    return real().read(fd, data, size);
  }
  int fsync(int fd) override {
    if (fault(directories_.count(fd) != 0 ? Op::kFsyncDir : Op::kFsyncFile)) return fail(error_);
    return real().fsync(fd);
  }
  int close(int fd) override {
    directories_.erase(fd);
    return real().close(fd);
  }
  int rename(const char* from, const char* to) override {
    if (read_only_) return fail(EROFS);
    if (fault(Op::kRename)) return fail(error_);
    return real().rename(from, to);
  }
  int unlink(const char* path) override {
    if (read_only_) return fail(EROFS);
    if (fault(Op::kUnlink)) return fail(error_);
    return real().unlink(path);
  }
  int mkdir(const char* path, unsigned mode) override {
    if (read_only_) return fail(EROFS);
    if (fault(Op::kMkdir)) return fail(error_);
    return real().mkdir(path, mode);
  }

 private:
  static platform::StoreSyscalls& real() { return platform::realStoreSyscalls(); }
  bool fault(Op op) {
    if (!armed_ || op != op_) return false;
    if (skip_ > 0) {
      --skip_;
      return false;
    }
    if (times_ == 0) return false;
    if (times_ > 0) --times_;
    return true;
  }
  int fail(int error_number) {
    ++failures_;
    return -error_number;
  }

  bool armed_ = false;
  bool read_only_ = false;
  Op op_ = Op::kWrite;
  int error_ = 0;
  int skip_ = 0;
  int times_ = -1;
  int failures_ = 0;
  bool partial_done_ = false;
  std::set<int> directories_;
};

}  // namespace fidpose::test
