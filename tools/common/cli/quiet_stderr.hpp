// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace fidpose::tools {

/// Sends the process's stderr (file descriptor 2) to /dev/null for the lifetime of the object.
///
/// Image and video decoders (libpng, libjpeg, FFmpeg) print their own warnings straight to stderr when
/// a file is corrupt; the tools report every bad input themselves in one line, so the decoders' lines are
/// silenced around decoding. Single-threaded use only; if /dev/null cannot be opened, nothing changes.
class QuietStderr {
 public:
  QuietStderr();
  ~QuietStderr();
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_fd_ = -1;
};

}  // namespace fidpose::tools
