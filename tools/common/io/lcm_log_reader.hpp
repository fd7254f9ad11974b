// SPDX-License-Identifier: Apache-2.0
#pragma once

// LCM log files (what `lcm-logger` records) read through LCM's own reader (lcm/eventlog.h). Each event
// is a sync word, the event number, the receive time, the channel and message lengths, the channel and
// the message (lcm_eventlog_write_event's layout). This wrapper adds what LCM's reader does not do:
// - a file that ends inside its last event (a logger stopped by a power loss) is read up to that event
//   with a warning, where LCM's reader just stops;
// - bytes that are not an event (where LCM's reader silently skips ahead to the next sync word) and
//   channel or message lengths past our limits are an error naming the byte offset and the event.
// Each header, and the sync word after its event, is checked before LCM's reader reads the event: LCM
// allocates the message length a header claims before reading it (Debian's LCM 1.3 crashes on a length of
// 2^31 - 1), so no unchecked header reaches it, and LCM's skipping ahead never happens.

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

/// Longest channel name and message the reader accepts (LCM's own reader takes channels up to 999 bytes and
/// messages up to 2 GiB; a log of this project holds images of at most 16 MiB).
inline constexpr std::int32_t kLcmLogMaxChannelBytes = 255;
inline constexpr std::int32_t kLcmLogMaxDataBytes = 64 << 20;

/// Reads the LCM log `path` and calls `on_event` for every event whose channel is `channel` (every event
/// when `channel` is empty), in file order. Throws ToolError naming the file, the byte offset and the
/// event for a file that cannot be opened, bytes that are not an event (no sync word where an event
/// should start) or an impossible channel or data length. A file that ends inside its last event (its
/// header, channel name or message cut short) is read up to that event, which is left out, and `warning`
/// is set to one line naming the file, the offset and how much is missing ("... the last event is cut
/// short ... the log ends there"); `warning` is cleared otherwise. Returns the number of whole events in
/// the file (all channels).
std::int64_t readLcmLog(const std::string& path, const std::string& channel,
                        const std::function<void(const LcmLogEvent&)>& on_event, std::string* warning);

}  // namespace fidpose::tools
