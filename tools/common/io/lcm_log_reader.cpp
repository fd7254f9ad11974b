// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/lcm_log_reader.hpp"

#include <lcm/eventlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "platform/files/regular_file.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {
namespace {

constexpr std::array<std::uint8_t, 4> kSyncWord = {0xED, 0xA1, 0xDA, 0x01};
/// Sync word, event number, timestamp, channel length, message length.
constexpr std::int64_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

struct LogCloser {
  void operator()(lcm_eventlog_t* log) const { lcm_eventlog_destroy(log); }
};
struct EventFreer {
  void operator()(lcm_eventlog_event_t* event) const { lcm_eventlog_free_event(event); }
};

std::int32_t bigEndian32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) << 24 |
                                   static_cast<std::uint32_t>(p[1]) << 16 |
                                   static_cast<std::uint32_t>(p[2]) << 8 | p[3]);
}

/// The header that should start at a byte of the file, as far as the file has it.
struct HeaderPeek {
  std::int64_t bytes = 0;  ///< how much of the header the file holds (0..kHeaderBytes)
  bool sync = false;       ///< those bytes start with (a prefix of) the sync word
  std::int32_t channel_bytes = 0;
  std::int32_t data_bytes = 0;
};

HeaderPeek peekHeader(int fd, std::int64_t at) {
  std::array<std::uint8_t, kHeaderBytes> header{};
  HeaderPeek peek;
  for (;;) {
    const ssize_t got = pread(fd, header.data() + peek.bytes, header.size() - peek.bytes, at + peek.bytes);
    if (got <= 0) break;
    peek.bytes += got;
  }
  peek.sync = true;
  for (std::size_t i = 0; i < kSyncWord.size() && static_cast<std::int64_t>(i) < peek.bytes; ++i) {
    peek.sync = peek.sync && header[i] == kSyncWord[i];
  }
  if (peek.bytes == kHeaderBytes) {
    peek.channel_bytes = bigEndian32(header.data() + 20);
    peek.data_bytes = bigEndian32(header.data() + 24);
  }
  return peek;
}

std::int64_t fileBytes(int fd, const std::string& path) {
  struct stat st {};
  if (fstat(fd, &st) != 0) throw ToolError(path + ": cannot read the size of the LCM log");
  return st.st_size;
}

/// What of the event at `at` is missing in a file of `file_bytes`, for the cut-short warning.
std::string missingPart(const HeaderPeek& next, std::int64_t at, std::int64_t file_bytes) {
  if (next.bytes < kHeaderBytes) {
    return "header: " + std::to_string(next.bytes) + " of " + std::to_string(kHeaderBytes) + " bytes";
  }
  const std::int64_t after_header = file_bytes - at - kHeaderBytes;
  if (after_header < next.channel_bytes) {
    return "channel name of " + std::to_string(next.channel_bytes) + " bytes, " +
           std::to_string(after_header) + " there";
  }
  return "message of " + std::to_string(next.data_bytes) + " bytes, " +
         std::to_string(after_header - next.channel_bytes) + " there";
}

void checkLengths(const HeaderPeek& next, const std::string& where) {
  if (next.channel_bytes <= 0 || next.channel_bytes > kLcmLogMaxChannelBytes) {
    throw ToolError(where + ": channel length " + std::to_string(next.channel_bytes) + " outside 1.." +
                    std::to_string(kLcmLogMaxChannelBytes) + ": the log is corrupt");
  }
  if (next.data_bytes < 0 || next.data_bytes > kLcmLogMaxDataBytes) {
    throw ToolError(where + ": message length " + std::to_string(next.data_bytes) + " outside 0.." +
                    std::to_string(kLcmLogMaxDataBytes) + ": the log is corrupt");
  }
}

}  // namespace

std::int64_t readLcmLog(const std::string& path, const std::string& channel,
                        const std::function<void(const LcmLogEvent&)>& on_event, std::string* warning) {
  warning->clear();
  // Only a regular file: LCM's reader would wait for ever on a FIFO. LCM opens the very file checked,
  // through the descriptor's /proc name (no second lookup of `path`).
  std::string open_error;
  const int checked = platform::openRegularFile(path, nullptr, &open_error);
  if (checked < 0) throw ToolError("LCM log: " + open_error);
  const std::string by_descriptor = "/proc/self/fd/" + std::to_string(checked);
  const std::unique_ptr<lcm_eventlog_t, LogCloser> log(lcm_eventlog_create(by_descriptor.c_str(), "r"));
  const int open_errno = errno;
  ::close(checked);
  if (!log) throw ToolError(path + ": cannot open the LCM log: " + std::strerror(open_errno));
  const int fd = fileno(log->f);
  std::int64_t end = 0;  // where the last whole event ends: where the next one must start
  std::int64_t events = 0;
  const auto where = [&](std::int64_t at, std::int64_t event) {
    return path + ": byte " + std::to_string(at) + " (event " + std::to_string(event) + " of the file)";
  };
  const auto refuseGarbage = [&](const HeaderPeek& peek, std::int64_t at, std::int64_t event) {
    if (peek.bytes > 0 && !peek.sync) {
      throw ToolError(where(at, event) + ": no LCM log sync word: not an LCM log, or the log is corrupt");
    }
  };
  HeaderPeek next = peekHeader(fd, 0);
  LcmLogEvent event;
  for (;;) {
    refuseGarbage(next, end, events + 1);
    const std::int64_t next_end = end + kHeaderBytes + next.channel_bytes + next.data_bytes;
    HeaderPeek after;
    if (next.bytes == kHeaderBytes) {
      checkLengths(next, where(end, events + 1));
      // LCM's reader (Debian's 1.3) reads the sync word after an event and drops the event, with a line on
      // stderr, when it is not there: that byte is checked first.
      after = peekHeader(fd, next_end);
      refuseGarbage(after, next_end, events + 2);
    }
    const std::unique_ptr<lcm_eventlog_event_t, EventFreer> e(lcm_eventlog_read_next_event(log.get()));
    if (!e) {
      if (std::ferror(log->f)) throw ToolError(path + ": read error in the LCM log");
      // LCM's reader stops both at the end of the file and inside a cut event.
      const std::int64_t file_bytes = fileBytes(fd, path);
      if (end < file_bytes) {
        *warning = "warning: " + where(end, events + 1) + ": the last event is cut short (" +
                   missingPart(next, end, file_bytes) + "): the log ends there, the event is left out";
      }
      return events;
    }
    if (e->channellen != next.channel_bytes || e->datalen != next.data_bytes) {
      throw ToolError(where(end, events + 1) +
                      ": LCM's reader read another event than the one there (the "
                      "file changed while it was read?)");
    }
    event.event_number = e->eventnum;
    event.utime = e->timestamp;
    event.offset = end;
    event.channel.assign(e->channel, static_cast<std::size_t>(e->channellen));
    ++events;
    end = next_end;
    next = after;
    if (!channel.empty() && event.channel != channel) continue;
    const auto* data = static_cast<const std::uint8_t*>(e->data);
    event.data.assign(data, data + e->datalen);
    on_event(event);
  }
}

}  // namespace fidpose::tools
