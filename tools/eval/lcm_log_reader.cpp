// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/lcm_log_reader.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>

#include "tools/common/tool_error.hpp"

namespace fidpose::tools {
namespace {

constexpr std::uint32_t kSyncWord = 0xEDA1DA01u;
constexpr std::size_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

std::uint64_t bigEndian(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

std::int64_t readLcmLog(const std::string& path, const std::string& channel,
                        const std::function<void(const LcmLogEvent&)>& on_event, std::string* warning) {
  warning->clear();
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw ToolError(path + ": cannot open the LCM log");
  std::int64_t offset = 0;
  std::int64_t events = 0;
  LcmLogEvent event;
  std::array<std::uint8_t, kHeaderBytes> header{};
  std::string where;
  // The file ended inside the event at `offset`: `what` of it is there, the rest is missing.
  const auto cutShort = [&](const std::string& what) {
    *warning = "warning: " + where + ": the last event is cut short (" + what +
               "): the log ends there, the event is left out";
    return events;
  };
  for (;;) {
    const std::size_t got = std::fread(header.data(), 1, header.size(), file.get());
    if (got == 0) break;
    where =
        path + ": byte " + std::to_string(offset) + " (event " + std::to_string(events + 1) + " of the file)";
    const std::uint64_t sync_prefix =
        bigEndian(header.data(), static_cast<int>(std::min<std::size_t>(got, 4)));
    const bool sync = got >= 4 ? static_cast<std::uint32_t>(sync_prefix) == kSyncWord
                               : sync_prefix == (kSyncWord >> (8 * (4 - got)));
    if (!sync) throw ToolError(where + ": no LCM log sync word: not an LCM log, or the log is corrupt");
    if (got < header.size()) {
      if (std::ferror(file.get())) break;
      return cutShort("header: " + std::to_string(got) + " of " + std::to_string(kHeaderBytes) + " bytes");
    }
    event.event_number = static_cast<std::int64_t>(bigEndian(header.data() + 4, 8));
    event.utime = static_cast<std::int64_t>(bigEndian(header.data() + 12, 8));
    event.offset = offset;
    const auto channel_bytes = static_cast<std::int32_t>(bigEndian(header.data() + 20, 4));
    const auto data_bytes = static_cast<std::int32_t>(bigEndian(header.data() + 24, 4));
    if (channel_bytes <= 0 || channel_bytes > kLcmLogMaxChannelBytes) {
      throw ToolError(where + ": channel length " + std::to_string(channel_bytes) + " outside 1.." +
                      std::to_string(kLcmLogMaxChannelBytes) + ": the log is corrupt");
    }
    if (data_bytes < 0 || data_bytes > kLcmLogMaxDataBytes) {
      throw ToolError(where + ": message length " + std::to_string(data_bytes) + " outside 0.." +
                      std::to_string(kLcmLogMaxDataBytes) + ": the log is corrupt");
    }
    event.channel.resize(static_cast<std::size_t>(channel_bytes));
    if (std::fread(event.channel.data(), 1, event.channel.size(), file.get()) != event.channel.size()) {
      if (std::ferror(file.get())) break;
      return cutShort("channel name of " + std::to_string(channel_bytes) + " bytes");
    }
    const bool wanted = channel.empty() || event.channel == channel;
    const std::string message_cut =
        "message on '" + event.channel + "' of " + std::to_string(data_bytes) + " bytes";
    if (wanted) {
      event.data.resize(static_cast<std::size_t>(data_bytes));
      const std::size_t read = std::fread(event.data.data(), 1, event.data.size(), file.get());
      if (read != event.data.size()) {
        if (std::ferror(file.get())) break;
        return cutShort(message_cut + ", " + std::to_string(read) + " there");
      }
    } else if (data_bytes > 0) {
      // Skip, but check the bytes are there: the file may end inside another channel's message.
      if (std::fseek(file.get(), data_bytes - 1, SEEK_CUR) != 0 || std::fgetc(file.get()) == EOF) {
        if (std::ferror(file.get())) break;
        return cutShort(message_cut);
      }
    }
    ++events;
    offset += static_cast<std::int64_t>(kHeaderBytes) + channel_bytes + data_bytes;
    if (wanted) on_event(event);
  }
  if (std::ferror(file.get())) throw ToolError(path + ": read error in the LCM log");
  return events;
}

}  // namespace fidpose::tools
