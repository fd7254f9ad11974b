// SPDX-License-Identifier: Apache-2.0
#include "platform/crypto/key_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "platform/crypto/hmac_sha256.hpp"
#include "platform/files/regular_file.hpp"

namespace fidpose::platform {
namespace {

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

/// False with `error` set when the key file is not the effective user's or is open to group or others.
bool checkKeyFileAccess(const struct stat& info, const std::string& where, std::string* error) {
  if (info.st_uid != ::geteuid()) {
    *error = where + "owned by uid " + std::to_string(info.st_uid) + ", not by this process's user (uid " +
             std::to_string(::geteuid()) + "); a key file must be its user's alone";
    return false;
  }
  const unsigned mode = static_cast<unsigned>(info.st_mode) & 07777U;
  if ((mode & 077U) != 0) {
    char octal[8];
    std::snprintf(octal, sizeof octal, "%04o", mode);
    *error = where + "permissions " + octal + " are too open: it must not be readable or writable by " +
             "group or others (chmod 600 it)";
    return false;
  }
  return true;
}

/// Wipes a buffer of key text when it goes out of scope.
struct WipeOnExit {
  std::span<std::uint8_t> bytes;
  ~WipeOnExit() { wipeSecret(bytes); }
};

}  // namespace

HmacKey::~HmacKey() { clear(); }

Status HmacKey::set(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kMinKeyBytes) {
    return Status::failure(StatusCode::kInvalidArgument, "key shorter than 32 bytes (64 hex digits)");
  }
  if (bytes.size() > kMaxKeyBytes) {
    return Status::failure(StatusCode::kInvalidArgument, "key longer than 128 bytes (256 hex digits)");
  }
  clear();
  std::memcpy(bytes_.data(), bytes.data(), bytes.size());
  size_ = bytes.size();
  return Status::success();
}

void HmacKey::clear() {
  wipeSecret(bytes_);
  size_ = 0;
}

Status parseKeyText(std::string_view text, HmacKey* key) {
  std::array<std::uint8_t, kMaxKeyBytes + 1> decoded{};
  const WipeOnExit wipe{decoded};
  std::size_t digits = 0;
  bool line_start = true;
  bool in_comment = false;
  int high = 0;
  for (const char c : text) {
    if (c == '\n') {
      line_start = true;
      in_comment = false;
      continue;
    }
    if (in_comment) continue;
    if (isBlank(c)) continue;
    if (c == '#' && line_start) {
      in_comment = true;
      continue;
    }
    line_start = false;
    const int v = hexValue(c);
    if (v < 0)
      return Status::failure(StatusCode::kParseError, "key holds a character that is not a hex digit");
    if (digits / 2 >= decoded.size()) {
      return Status::failure(StatusCode::kInvalidArgument, "key longer than 128 bytes (256 hex digits)");
    }
    if (digits % 2 == 0) {
      high = v;
    } else {
      decoded[digits / 2] = static_cast<std::uint8_t>(high * 16 + v);
    }
    ++digits;
  }
  if (digits % 2 != 0) return Status::failure(StatusCode::kParseError, "key has an odd number of hex digits");
  return key->set(std::span<const std::uint8_t>(decoded.data(), digits / 2));
}

Status loadKeyFile(const std::string& path, HmacKey* key, std::string* error) {
  const std::string where = "key file '" + path + "': ";
  struct stat info {};
  std::string open_error;
  const int fd = openRegularFile(path, &info, &open_error);
  if (fd < 0) {
    *error = "key file: " + open_error;
    return Status::failure(StatusCode::kIoError, "the key file cannot be opened or is not a regular file");
  }
  if (!checkKeyFileAccess(info, where, error)) {
    ::close(fd);
    return Status::failure(StatusCode::kRefused, "the key file is open to others or not ours");
  }
  if (static_cast<std::size_t>(info.st_size) > kMaxKeyFileBytes) {
    ::close(fd);
    *error = where + "larger than 4096 bytes; a key file holds one hex key";
    return Status::failure(StatusCode::kCapacityExceeded, "the key file is too large");
  }
  std::array<std::uint8_t, kMaxKeyFileBytes + 1> text{};
  const WipeOnExit wipe{text};
  std::size_t size = 0;
  while (size < text.size()) {
    const ssize_t n = ::read(fd, text.data() + size, text.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      *error = where + "read failed: " + std::strerror(e);
      return Status::failure(StatusCode::kIoError, "cannot read the key file");
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (size > kMaxKeyFileBytes) {
    *error = where + "larger than 4096 bytes; a key file holds one hex key";
    return Status::failure(StatusCode::kCapacityExceeded, "the key file is too large");
  }
  const Status parsed = parseKeyText(std::string_view(reinterpret_cast<const char*>(text.data()), size), key);
  if (!parsed.ok()) {
    *error = where + parsed.detail;
    return parsed;
  }
  return Status::success();
}

Status resolveKeyFilePath(const std::string& spec, std::string* path, std::string* error) {
  if (spec.compare(0, kCredentialPrefix.size(), kCredentialPrefix) != 0) {
    *path = spec;
    return Status::success();
  }
  const std::string name = spec.substr(kCredentialPrefix.size());
  if (name.empty() || name.find('/') != std::string::npos) {
    *error = "key file '" + spec + "': a credential name is one non-empty file name";
    return Status::failure(StatusCode::kInvalidArgument, "bad credential name");
  }
  const char* directory = std::getenv("CREDENTIALS_DIRECTORY");
  if (directory == nullptr || *directory == '\0') {
    *error = "key file '" + spec +
             "': $CREDENTIALS_DIRECTORY is not set (run under systemd with LoadCredential=" + name +
             ":/path/of/the/key, or give the key file's path)";
    return Status::failure(StatusCode::kInvalidArgument, "no credentials directory");
  }
  *path = std::string(directory) + "/" + name;
  return Status::success();
}

}  // namespace fidpose::platform
