// SPDX-License-Identifier: Apache-2.0
#include "tools/common/cli/quiet_stderr.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

namespace fidpose::tools {

QuietStderr::QuietStderr() {
  std::fflush(stderr);
  const int null_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null_fd < 0) return;
  saved_fd_ = ::dup(STDERR_FILENO);
  if (saved_fd_ >= 0 && ::dup2(null_fd, STDERR_FILENO) < 0) {
    ::close(saved_fd_);
    saved_fd_ = -1;
  }
  ::close(null_fd);
}

QuietStderr::~QuietStderr() {
  if (saved_fd_ < 0) return;
  std::fflush(stderr);
  ::dup2(saved_fd_, STDERR_FILENO);
  ::close(saved_fd_);
}

}  // namespace fidpose::tools
