// SPDX-License-Identifier: Apache-2.0
#include "firmware/map/map_store.hpp"

#include <charconv>
#include <cstdio>

#include "platform/crypto/hmac_sha256.hpp"

namespace fidpose::node {
namespace {

constexpr std::string_view kMagic = "fidpose_map_store";

std::span<const std::uint8_t> bytesOf(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

/// The SHA-256 of `text` in lower-case hex; empty when libcrypto fails.
std::string sha256Hex(std::string_view text) {
  platform::Digest256 digest{};
  if (!platform::sha256(bytesOf(text), &digest)) return {};
  static const char kDigits[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * digest.size());
  for (const std::uint8_t b : digest) {
    hex.push_back(kDigits[b >> 4]);
    hex.push_back(kDigits[b & 15]);
  }
  return hex;
}

/// Takes the next line from `rest` (without its newline); false when there is no newline left.
bool takeLine(std::string_view* rest, std::string_view* line) {
  const std::size_t end = rest->find('\n');
  if (end == std::string_view::npos) return false;
  *line = rest->substr(0, end);
  *rest = rest->substr(end + 1);
  return true;
}

/// Splits "<key> <v1> <v2> ..." into `key` and the values after it (separated by single spaces).
bool startsWithKey(std::string_view line, std::string_view key, std::string_view* values) {
  if (line.size() <= key.size() + 1 || line.substr(0, key.size()) != key || line[key.size()] != ' ') {
    return false;
  }
  *values = line.substr(key.size() + 1);
  return true;
}

/// Parses the next space-separated integer of `values` (advancing it); false when it is not one.
template <typename Int>
bool takeInt(std::string_view* values, Int* value) {
  const std::size_t space = values->find(' ');
  const std::string_view text = values->substr(0, space);
  *values = space == std::string_view::npos ? std::string_view() : values->substr(space + 1);
  if (text.empty()) return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

Status damaged(std::string* error, const std::string& what) {
  *error = "map store: " + what + ": the store is damaged";
  return Status::failure(StatusCode::kParseError, "map store damaged");
}

/// Reads the floor lines into `floors`, leaving `rest` at the first line that is not one.
bool readFloors(std::string_view* rest, SequenceFloors* floors, std::string* what) {
  std::string_view line;
  std::string_view values;
  std::string_view after = *rest;
  std::int64_t all = -1;
  if (!takeLine(&after, &line) || !startsWithKey(line, "floor_all", &values) || !takeInt(&values, &all) ||
      !values.empty() || all < 0) {
    *what = "missing or bad floor_all line";
    return false;
  }
  floors->raiseAll(all);
  *rest = after;
  std::int32_t previous_id = 0;
  for (std::size_t n = 0; takeLine(&after, &line) && startsWithKey(line, "floor", &values); ++n) {
    std::int32_t key_id = 0;
    std::int64_t seq = 0;
    if (n == SequenceFloors::kMaxKeys || !takeInt(&values, &key_id) || !takeInt(&values, &seq) ||
        !values.empty() || seq <= all || (n > 0 && key_id <= previous_id) || !floors->raise(key_id, seq)) {
      *what = "bad floor line " + std::to_string(n + 1);
      return false;
    }
    previous_id = key_id;
    *rest = after;
  }
  return true;
}

}  // namespace

std::string encodeStoreGeneration(const StoreGeneration& g) {
  std::string header = std::string(kMagic) + " " + std::to_string(kMapStoreFormatVersion) + "\n";
  header += "generation " + std::to_string(g.generation) + "\n";
  header += "floor_all " + std::to_string(g.floors.allKeys()) + "\n";
  for (std::size_t i = 0; i < g.floors.size(); ++i) {
    header +=
        "floor " + std::to_string(g.floors.keyId(i)) + " " + std::to_string(g.floors.ownFloor(i)) + "\n";
  }
  header += "upload " + std::to_string(g.upload_key_id) + " " + std::to_string(g.upload_seq) + " " +
            std::to_string(g.upload.size()) + "\n";
  const std::string upload_hex = sha256Hex(g.upload);
  if (upload_hex.empty()) return {};
  header += "upload_sha256 " + upload_hex + "\n";
  const std::string header_hex = sha256Hex(header);
  if (header_hex.empty()) return {};
  header += "header_sha256 " + header_hex + "\n\n";
  header += g.upload;
  return header;
}

Status decodeStoreGeneration(std::string_view bytes, StoreGeneration* out, std::string* error) {
  // The header digest first: nothing of a damaged header is believed.
  const std::size_t digest_at = bytes.find("\nheader_sha256 ");
  if (bytes.substr(0, kMagic.size() + 1) != std::string(kMagic) + " ") {
    return damaged(error, "the first line is not 'fidpose_map_store <format>'");
  }
  if (digest_at == std::string_view::npos) return damaged(error, "no header_sha256 line");
  const std::string_view header = bytes.substr(0, digest_at + 1);
  std::string_view rest = bytes.substr(digest_at + 1);
  std::string_view line;
  std::string_view values;
  if (!takeLine(&rest, &line) || !startsWithKey(line, "header_sha256", &values)) {
    return damaged(error, "bad header_sha256 line");
  }
  const std::string header_hex = sha256Hex(header);
  if (header_hex.empty()) {
    *error = "map store: SHA-256 unavailable (libcrypto failed)";
    return Status::failure(StatusCode::kUnavailable, "libcrypto SHA-256 failed");
  }
  if (values != header_hex) return damaged(error, "header_sha256 does not match the header");
  if (rest.empty() || rest.front() != '\n') return damaged(error, "no empty line after the header");
  const std::string_view upload = rest.substr(1);

  std::string_view fields = header;
  int format = 0;
  if (!takeLine(&fields, &line) || !startsWithKey(line, kMagic, &values) || !takeInt(&values, &format) ||
      !values.empty()) {
    return damaged(error, "the first line is not 'fidpose_map_store <format>'");
  }
  if (format != kMapStoreFormatVersion) {
    *error = "map store: unsupported store format " + std::to_string(format) + " (this node reads " +
             std::to_string(kMapStoreFormatVersion) + "; provision the store again)";
    return Status::failure(StatusCode::kParseError, "map store format not supported");
  }
  StoreGeneration g;
  if (!takeLine(&fields, &line) || !startsWithKey(line, "generation", &values) ||
      !takeInt(&values, &g.generation) || !values.empty() || g.generation == 0) {
    return damaged(error, "missing or bad generation line");
  }
  std::string what;
  if (!readFloors(&fields, &g.floors, &what)) return damaged(error, what);
  std::size_t upload_bytes = 0;
  if (!takeLine(&fields, &line) || !startsWithKey(line, "upload", &values) ||
      !takeInt(&values, &g.upload_key_id) || !takeInt(&values, &g.upload_seq) ||
      !takeInt(&values, &upload_bytes) || !values.empty() || g.upload_seq < 0 ||
      (upload_bytes == 0) != (g.upload_seq == 0 && g.upload_key_id == 0) ||
      (upload_bytes > 0 && g.floors.floorOf(g.upload_key_id) < g.upload_seq)) {
    return damaged(error, "missing or bad upload line");
  }
  if (!takeLine(&fields, &line) || !startsWithKey(line, "upload_sha256", &values) || !fields.empty()) {
    return damaged(error, "missing or bad upload_sha256 line");
  }
  if (upload.size() != upload_bytes) {
    return damaged(error, "the upload is " + std::to_string(upload.size()) + " bytes, the header says " +
                              std::to_string(upload_bytes));
  }
  if (sha256Hex(upload) != values) return damaged(error, "upload_sha256 does not match the upload");
  g.upload.assign(upload);
  *out = std::move(g);
  return Status::success();
}

}  // namespace fidpose::node
