// SPDX-License-Identifier: Apache-2.0
#include "platform/files/regular_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fidpose::platform {

namespace {

std::string describe(const char* what, const std::string& path, int err) {
  const char* cause = std::strerror(err);
  if (err == ELOOP) cause = "too many levels of symbolic links (a loop?)";
  return std::string(what) + " '" + path + "': " + cause;
}

/// What a file that is not a regular file is, for the error.
const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

}  // namespace

int openRegularFile(const std::string& path, struct ::stat* info, std::string* error) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer, for ever. A regular file
  // ignores it; it is cleared before the descriptor is handed out.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    *error = describe("cannot open", path, errno);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    *error = describe("cannot stat", path, errno);
    ::close(fd);
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    *error = "'" + path + "' is not a regular file (it is " + kindOf(st.st_mode) + ")";
    ::close(fd);
    return -1;
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    *error = describe("cannot set up", path, errno);
    ::close(fd);
    return -1;
  }
  if (info != nullptr) *info = st;
  return fd;
}

}  // namespace fidpose::platform
