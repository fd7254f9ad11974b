#include "platform/store/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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

namespace {

std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

FileWriteResult failure(FileStep step, int error_number) { return {step, error_number}; }

/// Writes all of `bytes` to `fd`, retrying on EINTR and short writes; errno of the failure, 0 on success.
int writeAll(int fd, std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

int fsyncRetrying(int fd) {
  while (::fsync(fd) != 0) {
    if (errno != EINTR) return errno;
  }
  return 0;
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
  if (path.empty() || path.back() == '/') return failure(FileStep::kPath, EINVAL);
  const std::string temp = temporaryPathFor(path);
  int fd = -1;
  do {
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, static_cast<mode_t>(mode));
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) return failure(FileStep::kOpenTemp, errno);

  FileStep step = FileStep::kNone;
  int error_number = writeAll(fd, bytes);
  if (error_number != 0) {
    step = FileStep::kWrite;
  } else if ((error_number = fsyncRetrying(fd)) != 0) {
    step = FileStep::kSyncTemp;
  }
  // close() is not retried on EINTR: on Linux the descriptor is released either way.
  if (::close(fd) != 0 && step == FileStep::kNone) {
    step = FileStep::kCloseTemp;
    error_number = errno;
  }
  if (step == FileStep::kNone && ::rename(temp.c_str(), path.c_str()) != 0) {
    step = FileStep::kRename;
    error_number = errno;
  }
  if (step != FileStep::kNone) {
    ::unlink(temp.c_str());
    return failure(step, error_number);
  }

  const std::string dir = directoryOf(path);
  int dir_fd = -1;
  do {
    dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  } while (dir_fd < 0 && errno == EINTR);
  if (dir_fd < 0) return failure(FileStep::kOpenDir, errno);
  error_number = fsyncRetrying(dir_fd);
  ::close(dir_fd);
  if (error_number != 0) return failure(FileStep::kSyncDir, error_number);
  return {};
}

}  // namespace fidpose::platform
