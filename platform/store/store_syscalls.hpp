// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>

namespace fidpose::platform {

/// The file system calls the atomic store makes (atomic_file.hpp), behind one seam so that tests can inject
/// the failures a real disk gives (ENOSPC, EIO on fsync, EROFS, a directory that vanished) without a
/// faulty disk. Every call returns a negative errno on failure (never sets `errno` for the caller), like
/// the kernel's convention; none retries EINTR (the callers do); none allocates.
class StoreSyscalls {
 public:
  virtual ~StoreSyscalls() = default;

  /// open(2) with `flags` and `mode`. A descriptor >= 0, or -errno.
  virtual int open(const char* path, int flags, unsigned mode) = 0;
  /// write(2): the bytes written (>= 0), or -errno.
  virtual long write(int fd, const void* data, std::size_t size) = 0;
  /// read(2): the bytes read (0 at the end), or -errno.
  virtual long read(int fd, void* data, std::size_t size) = 0;
  /// fsync(2) of a file or a directory descriptor. 0 or -errno.
  virtual int fsync(int fd) = 0;
  /// close(2). 0 or -errno (the descriptor is released either way on Linux).
  virtual int close(int fd) = 0;
  /// rename(2). 0 or -errno.
  virtual int rename(const char* from, const char* to) = 0;
  /// unlink(2). 0 or -errno.
  virtual int unlink(const char* path) = 0;
  /// mkdir(2). 0 or -errno.
  virtual int mkdir(const char* path, unsigned mode) = 0;
};

/// The seam that forwards to the C library. Stateless; the returned object lives for the whole program.
StoreSyscalls& realStoreSyscalls();

}  // namespace fidpose::platform
