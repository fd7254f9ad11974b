// SPDX-License-Identifier: Apache-2.0
#pragma once

// A reader of LCM log files (what `lcm-logger` records): a sequence of events, each
//   sync word 0xEDA1DA01 (int32), event number (int64), timestamp (int64, microseconds), channel length
//   (int32), data length (int32), the channel's bytes, the message's bytes
// all integers big-endian. Written here rather than through lcm_eventlog_read_next_event because LCM's
// reader skips ahead to the next sync word on garbage and treats a truncated last event as the end of the
// file, while `fidpose eval` must tell the user that the log is damaged and where. A file that ends
// inside its last event is what a logger stopped by a power loss leaves: that is read with a warning.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fidpose::tools {

/// One event of an LCM log.
struct LcmLogEvent {
  std::int64_t event_number = 0;  ///< the logger's counter (gaps are events it dropped)
  std::int64_t utime = 0;         ///< the logger's receive time, microseconds since the Unix epoch
  std::int64_t offset = 0;        ///< where the event starts in the file, bytes
  std::string channel;
  std::vector<std::uint8_t> data;  ///< the message as published (fingerprint first)
};

/// Longest channel name and message the reader accepts (LCM's own limits are 255 and ~4 GiB; a log of
/// this project holds images of at most 16 MiB).
inline constexpr std::int32_t kLcmLogMaxChannelBytes = 255;
inline constexpr std::int32_t kLcmLogMaxDataBytes = 64 << 20;

/// Reads the LCM log `path` and calls `on_event` for every event whose channel is `channel` (every event
/// when `channel` is empty), in file order. Throws ToolError naming the file, the byte offset and the
/// event for a file that cannot be opened, a bad sync word or an impossible channel or data length. A
/// file that ends inside its last event (its header, channel name or message cut short) is read up to
/// that event, which is left out, and `warning` is set to one line naming the file, the offset and how
/// much is missing ("... the last event is cut short ... the log ends there"); `warning` is cleared
/// otherwise. Returns the number of whole events in the file (all channels).
std::int64_t readLcmLog(const std::string& path, const std::string& channel,
                        const std::function<void(const LcmLogEvent&)>& on_event, std::string* warning);

}  // namespace fidpose::tools
