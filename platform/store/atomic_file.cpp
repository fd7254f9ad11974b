// SPDX-License-Identifier: Apache-2.0
#include "platform/store/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>

namespace fidpose::platform {

const char* fileStepName(FileStep step) {
  switch (step) {
    case FileStep::kNone: return "ok";
    case FileStep::kPath: return "invalid destination";
    case FileStep::kOpenTemp: return "creating";
    case FileStep::kWrite: return "writing";
    case FileStep::kSyncTemp: return "fsync of";
    case FileStep::kCloseTemp: return "closing";
    case FileStep::kRename: return "renaming over";
    case FileStep::kOpenDir: return "opening the directory of";
    case FileStep::kSyncDir: return "fsync of the directory of";
  }
  return "?";
}

std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

namespace {

FileWriteResult failure(FileStep step, int error_number) { return {step, error_number}; }

int openRetrying(StoreSyscalls& sys, const char* path, int flags, unsigned mode) {
  int fd = -EINTR;
  while (fd == -EINTR) fd = sys.open(path, flags, mode);
  return fd;
}

/// Writes all of `bytes` to `fd`, retrying on EINTR and short writes; errno of the failure, 0 on success.
int writeAll(StoreSyscalls& sys, int fd, std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const long n = sys.write(fd, bytes.data() + done, bytes.size() - done);
    if (n == -EINTR) continue;
    if (n < 0) return static_cast<int>(-n);
    if (n == 0) return EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

int fsyncRetrying(StoreSyscalls& sys, int fd) {
  int rc = -EINTR;
  while (rc == -EINTR) rc = sys.fsync(fd);
  return -rc;
}

/// Opens the directory of `path` and fsyncs it (making a rename or unlink in it durable).
FileWriteResult syncDirectoryOf(StoreSyscalls& sys, const std::string& path) {
  const std::string dir = directoryOf(path);
  const int dir_fd = openRetrying(sys, dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC, 0);
  if (dir_fd < 0) return failure(FileStep::kOpenDir, -dir_fd);
  const int error_number = fsyncRetrying(sys, dir_fd);
  sys.close(dir_fd);
  if (error_number != 0) return failure(FileStep::kSyncDir, error_number);
  return {};
}

}  // namespace

std::string FileWriteResult::describe(const std::string& path) const {
  if (ok()) return "ok";
  const bool on_temp = failed_step == FileStep::kOpenTemp || failed_step == FileStep::kWrite ||
                       failed_step == FileStep::kSyncTemp || failed_step == FileStep::kCloseTemp;
  const std::string file = on_temp ? temporaryPathFor(path) : path;
  const char* name = strerrorname_np(error_number);
  std::string text = std::string(fileStepName(failed_step)) + " '" + file + "' failed: ";
  if (name != nullptr) {
    text += name;
  } else {
    text += "errno " + std::to_string(error_number);
  }
  text += std::string(" (") + std::strerror(error_number) + ")";
  return text;
}

std::string temporaryPathFor(const std::string& path) { return path + ".tmp"; }

FileWriteResult replaceFileAtomically(const std::string& path, std::span<const std::uint8_t> bytes,
                                      unsigned mode) {
  return replaceFileAtomically(realStoreSyscalls(), path, bytes, mode);
}

FileWriteResult replaceFileAtomically(StoreSyscalls& sys, const std::string& path,
                                      std::span<const std::uint8_t> bytes, unsigned mode) {
  if (path.empty() || path.back() == '/') return failure(FileStep::kPath, EINVAL);
  const std::string temp = temporaryPathFor(path);
  const int fd = openRetrying(sys, temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) return failure(FileStep::kOpenTemp, -fd);

  FileStep step = FileStep::kNone;
  int error_number = writeAll(sys, fd, bytes);
  if (error_number != 0) {
    step = FileStep::kWrite;
  } else if ((error_number = fsyncRetrying(sys, fd)) != 0) {
    step = FileStep::kSyncTemp;
  }
  // close() is not retried on EINTR: on Linux the descriptor is released either way.
  const int closed = sys.close(fd);
  if (closed != 0 && step == FileStep::kNone) {
    step = FileStep::kCloseTemp;
    error_number = -closed;
  }
  if (step == FileStep::kNone) {
    const int renamed = sys.rename(temp.c_str(), path.c_str());
    if (renamed != 0) {
      step = FileStep::kRename;
      error_number = -renamed;
    }
  }
  if (step != FileStep::kNone) {
    sys.unlink(temp.c_str());
    return failure(step, error_number);
  }
  return syncDirectoryOf(sys, path);
}

FileWriteResult removeFileDurably(StoreSyscalls& sys, const std::string& path) {
  const int removed = sys.unlink(path.c_str());
  if (removed != 0 && removed != -ENOENT) return failure(FileStep::kRename, -removed);
  return syncDirectoryOf(sys, path);
}

FileReadResult readFileBytes(StoreSyscalls& sys, const std::string& path, std::size_t max_bytes,
                             std::string* bytes) {
  bytes->clear();
  const int fd = openRetrying(sys, path.c_str(), O_RDONLY | O_CLOEXEC, 0);
  if (fd < 0) return {-fd};
  int error_number = 0;
  char chunk[65536];
  for (;;) {
    const long n = sys.read(fd, chunk, sizeof chunk);
    if (n == -EINTR) continue;
    if (n < 0) {
      error_number = static_cast<int>(-n);
      break;
    }
    if (n == 0) break;
    if (bytes->size() + static_cast<std::size_t>(n) > max_bytes) {
      error_number = EFBIG;
      break;
    }
    bytes->append(chunk, static_cast<std::size_t>(n));
  }
  sys.close(fd);
  if (error_number != 0) bytes->clear();
  return {error_number};
}

}  // namespace fidpose::platform
