// SPDX-License-Identifier: Apache-2.0
#include "platform/files/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "platform/files/regular_file.hpp"

namespace fidpose::platform {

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
      *error = "cannot read '" + path + "': " + std::strerror(errno);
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
