// SPDX-License-Identifier: Apache-2.0
#include "platform/files/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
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
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer, for ever. It changes
  // nothing for a regular file, the only kind read.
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
  if (info != nullptr) *info = st;
  return fd;
}

bool readTextFile(const std::string& path, std::string* text, std::string* error, std::size_t max_bytes) {
  struct stat st {};
  const int fd = openRegularFile(path, &st, error);
  if (fd < 0) return false;
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    *error = "'" + path + "' is larger than " + std::to_string(max_bytes) + " bytes";
    ::close(fd);
    return false;
  }
  std::string buffer;
  buffer.resize(static_cast<std::size_t>(st.st_size));
  std::size_t used = 0;
  while (true) {
    if (used == buffer.size()) {
      // The file may have grown since fstat; read on in chunks, within the limit.
      if (buffer.size() >= max_bytes) {
        char probe = 0;
        const ssize_t extra = ::read(fd, &probe, 1);
        if (extra == 0) break;
        *error = "'" + path + "' is larger than " + std::to_string(max_bytes) + " bytes";
        ::close(fd);
        return false;
      }
      buffer.resize(std::min(max_bytes, buffer.size() + 4096));
    }
    const ssize_t n = ::read(fd, buffer.data() + used, buffer.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = describe("cannot read", path, errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  buffer.resize(used);
  *text = std::move(buffer);
  return true;
}

}  // namespace fidpose::platform
