// SPDX-License-Identifier: Apache-2.0
// The LCM log reader of `fidpose eval` (tools/common/io/lcm_log_reader.hpp) on arbitrary files: never
// crashes; it reads the events or throws ToolError, and every event it hands over lies inside the file.
// The input is the file (held in a memfd, so no disk is touched); its first byte chooses the channel
// filter (every channel, or only FIDPOSE_POSE).
#include <sys/mman.h>
#include <unistd.h>

#include <string>

#include "fuzz_input.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/lcm_log_reader.hpp"

namespace {

int memoryFile() {
  static const int fd = memfd_create("fuzz_lcm_log", 0);
  FUZZ_CHECK(fd >= 0);
  return fd;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose::tools;
  if (size == 0) return 0;
  const int fd = memoryFile();
  FUZZ_CHECK(ftruncate(fd, 0) == 0);
  FUZZ_CHECK(pwrite(fd, data + 1, size - 1, 0) == static_cast<ssize_t>(size - 1));
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  const std::string channel = data[0] % 2 == 0 ? "" : "FIDPOSE_POSE";
  std::int64_t handed = 0;
  std::string warning;
  try {
    const std::int64_t events = readLcmLog(
        path, channel,
        [&](const LcmLogEvent& event) {
          ++handed;
          FUZZ_CHECK(event.offset >= 0);
          FUZZ_CHECK(static_cast<std::size_t>(event.offset) + 24 + event.channel.size() + event.data.size() <=
                     size - 1);
          if (!channel.empty()) FUZZ_CHECK(event.channel == channel);
        },
        &warning);
    FUZZ_CHECK(handed <= events);
  } catch (const ToolError&) {}
  return 0;
}
