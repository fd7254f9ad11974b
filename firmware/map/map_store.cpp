#include "firmware/map/map_store.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>

#include <sys/stat.h>

#include "map/map_yaml.hpp"
#include "platform/crypto/hmac_sha256.hpp"
#include "platform/files/text_file.hpp"

namespace fidpose::node {
namespace {

constexpr std::string_view kMagic = "fidpose_map_store";
constexpr std::size_t kMaxStoreBytes = 256u << 20;

std::string hexOf(const platform::Digest256& digest) {
  static const char kDigits[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * digest.size());
  for (const std::uint8_t b : digest) {
    hex.push_back(kDigits[b >> 4]);
    hex.push_back(kDigits[b & 15]);
  }
  return hex;
}

std::span<const std::uint8_t> bytesOf(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

/// Takes the next header line "<key> <value>" from `rest`; false when the line is missing or its key is
/// not `key`.
bool takeField(std::string_view* rest, std::string_view key, std::string_view* value) {
  const std::size_t end = rest->find('\n');
  if (end == std::string_view::npos) return false;
  const std::string_view line = rest->substr(0, end);
  *rest = rest->substr(end + 1);
  if (line.size() <= key.size() + 1 || line.substr(0, key.size()) != key || line[key.size()] != ' ') {
    return false;
  }
  *value = line.substr(key.size() + 1);
  return true;
}

template <typename Int>
bool parseInt(std::string_view text, Int* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

Status damaged(std::string* error, const std::string& what) {
  *error = "map store: " + what + ": the store is damaged";
  return Status::failure(StatusCode::kParseError, "map store damaged");
}

}  // namespace

std::string encodeMapStore(const MarkerMap& map, std::int64_t sender_seq) {
  const std::string map_text = formatMarkerMap(map);
  if (map_text.empty()) return {};
  platform::Digest256 digest{};
  if (!platform::sha256(bytesOf(map_text), &digest)) return {};
  char header[256];
  const int n = std::snprintf(header, sizeof(header),
                              "%.*s %d\nsender_seq %lld\nversion %lld\nmap_bytes %zu\nmap_sha256 %s\n\n",
                              static_cast<int>(kMagic.size()), kMagic.data(), kMapStoreFormatVersion,
                              static_cast<long long>(sender_seq), static_cast<long long>(map.version()),
                              map_text.size(), hexOf(digest).c_str());
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof(header)) return {};
  std::string text;
  text.reserve(static_cast<std::size_t>(n) + map_text.size());
  text.append(header, static_cast<std::size_t>(n));
  text += map_text;
  return text;
}

Status decodeMapStore(std::string_view text, MarkerMap* map, MarkerMap* scratch, std::int64_t* sender_seq,
                      std::string* error) {
  std::string_view rest = text;
  std::string_view value;
  int format = 0;
  if (!takeField(&rest, kMagic, &value) || !parseInt(value, &format)) {
    return damaged(error, "the first line is not 'fidpose_map_store <format>'");
  }
  if (format != kMapStoreFormatVersion) {
    *error = "map store: unsupported store format " + std::string(value);
    return Status::failure(StatusCode::kParseError, "map store format not supported");
  }
  std::int64_t seq = 0;
  if (!takeField(&rest, "sender_seq", &value) || !parseInt(value, &seq) || seq < 0) {
    return damaged(error, "missing or bad sender_seq line");
  }
  std::int64_t version = 0;
  if (!takeField(&rest, "version", &value) || !parseInt(value, &version) || version < 0) {
    return damaged(error, "missing or bad version line");
  }
  std::size_t map_bytes = 0;
  if (!takeField(&rest, "map_bytes", &value) || !parseInt(value, &map_bytes)) {
    return damaged(error, "missing or bad map_bytes line");
  }
  std::string_view digest_hex;
  if (!takeField(&rest, "map_sha256", &digest_hex) || digest_hex.size() != 2 * platform::kSha256Bytes) {
    return damaged(error, "missing or bad map_sha256 line");
  }
  if (rest.empty() || rest.front() != '\n') return damaged(error, "no empty line after the header");
  rest.remove_prefix(1);
  if (rest.size() != map_bytes) {
    return damaged(error, "the map text is " + std::to_string(rest.size()) + " bytes, the header says " +
                              std::to_string(map_bytes));
  }
  platform::Digest256 digest{};
  if (!platform::sha256(bytesOf(rest), &digest)) {
    *error = "map store: SHA-256 unavailable (libcrypto failed)";
    return Status::failure(StatusCode::kUnavailable, "libcrypto SHA-256 failed");
  }
  if (hexOf(digest) != digest_hex) return damaged(error, "map_sha256 does not match the map text");

  // On success the new map is in `map` and the old one in `scratch`; on failure `map` is untouched.
  const MapParseError parsed = parseMarkerMap(rest, map, scratch);
  if (!parsed.ok()) {
    *error = std::string("map store: the map text does not read: ") + parsed.message;
    return Status::failure(parsed.code, "map store holds an unreadable map");
  }
  if (map->version() != version) {
    map->swap(*scratch);
    return damaged(error, "the header version and the map's version disagree");
  }
  *sender_seq = seq;
  return Status::success();
}

Status readMapStore(const std::string& path, MarkerMap* map, MarkerMap* scratch, std::int64_t* sender_seq,
                    bool* found, std::string* error) {
  *found = false;
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 && errno == ENOENT) return Status::success();
  *found = true;
  std::string text;
  std::string read_error;
  if (!platform::readTextFile(path, &text, &read_error, kMaxStoreBytes)) {
    *error = "map store: " + read_error;
    return Status::failure(StatusCode::kIoError, "map store cannot be read");
  }
  const Status status = decodeMapStore(text, map, scratch, sender_seq, error);
  if (!status.ok()) *error = "'" + path + "': " + *error;
  return status;
}

}  // namespace fidpose::node
