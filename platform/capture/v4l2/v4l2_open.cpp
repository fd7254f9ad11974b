// SPDX-License-Identifier: Apache-2.0
// The factory declared in platform/capture/capture_config.hpp: the real kernel behind the seam.
#include <cstdio>
#include <string>

#include "platform/capture/capture_config.hpp"
#include "platform/capture/v4l2/v4l2_source.hpp"

namespace fidpose::platform {

Status openV4l2Source(const V4l2Config& config, std::unique_ptr<FrameSource>* source) {
  source->reset();
  std::unique_ptr<V4l2Source> v4l2;
  const Status status = openV4l2Source(config, &realV4l2Syscalls(), &v4l2);
  if (!status.ok()) {
    return status;
  }
  // The factory hands out a FrameSource, so the caller cannot ask for the warnings: they go to stderr.
  const std::string& warnings = v4l2->warnings();
  std::size_t begin = 0;
  while (begin < warnings.size()) {
    std::size_t end = warnings.find('\n', begin);
    if (end == std::string::npos) end = warnings.size();
    std::fprintf(stderr, "v4l2 %s: %.*s\n", config.device.c_str(), static_cast<int>(end - begin),
                 warnings.data() + begin);
    begin = end + 1;
  }
  *source = std::move(v4l2);
  return Status::success();
}

}  // namespace fidpose::platform
