// SPDX-License-Identifier: Apache-2.0
// The key file: its format, refusal of short, long and malformed keys with the key held kept, refusal of
// a file open to group or others or owned by another user, and credential:NAME paths.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "platform/crypto/key_file.hpp"

using namespace fidpose;
using namespace fidpose::platform;

namespace {

const std::string kHex32 = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

std::string writeTemp(const std::string& name, const std::string& text, mode_t mode) {
  const std::string path = "/tmp/fidpose_key_test_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary) << text;
  REQUIRE(::chmod(path.c_str(), mode) == 0);
  return path;
}

}  // namespace

TEST_CASE("key text in hex with comments and line breaks reads", "[platform_crypto]") {
  HmacKey key;
  const std::string text = "# fidpose map key\n  # made with openssl rand -hex 32\n" + kHex32.substr(0, 30) +
                           "\n" + kHex32.substr(30) + "  \r\n";
  REQUIRE(parseKeyText(text, &key).ok());
  REQUIRE(key.bytes().size() == 32);
  for (std::size_t i = 0; i < 32; ++i) CHECK(key.bytes()[i] == i);
  HmacKey upper;
  std::string upper_text = "AbCdEf" + kHex32.substr(6);
  REQUIRE(parseKeyText(upper_text, &upper).ok());
  CHECK(upper.bytes()[0] == 0xab);
  CHECK(upper.bytes()[2] == 0xef);
}

TEST_CASE("bad key text is refused and the key held stays", "[platform_crypto]") {
  HmacKey key;
  REQUIRE(parseKeyText(kHex32, &key).ok());
  SECTION("short key") {
    const Status s = parseKeyText(kHex32.substr(0, 62), &key);
    CHECK(s.code == StatusCode::kInvalidArgument);
    CHECK(std::string(s.detail).find("shorter than 32 bytes") != std::string::npos);
  }
  SECTION("empty key") { CHECK(parseKeyText("# nothing\n", &key).code == StatusCode::kInvalidArgument); }
  SECTION("long key") {
    CHECK(parseKeyText(std::string(258, 'a'), &key).code == StatusCode::kInvalidArgument);
  }
  SECTION("not hex") { CHECK(parseKeyText(kHex32 + "zz", &key).code == StatusCode::kParseError); }
  SECTION("odd digit count") { CHECK(parseKeyText(kHex32 + "a", &key).code == StatusCode::kParseError); }
  SECTION("comment after digits on a line") {
    CHECK(parseKeyText(kHex32 + " # key", &key).code == StatusCode::kParseError);
  }
  REQUIRE(key.bytes().size() == 32);
  CHECK(key.bytes()[31] == 31);
}

TEST_CASE("the longest key reads", "[platform_crypto]") {
  HmacKey key;
  REQUIRE(parseKeyText(std::string(256, 'c'), &key).ok());
  CHECK(key.bytes().size() == kMaxKeyBytes);
}

TEST_CASE("a key file loads only when it is its user's alone", "[platform_crypto]") {
  HmacKey key;
  std::string error;
  const std::string private_path = writeTemp("private", kHex32 + "\n", 0600);
  REQUIRE(loadKeyFile(private_path, &key, &error).ok());
  CHECK(key.bytes().size() == 32);
  const std::string read_only = writeTemp("read_only", kHex32 + "\n", 0400);
  CHECK(loadKeyFile(read_only, &key, &error).ok());
  key.clear();

  SECTION("open to group or others, as OpenSSH refuses a private key") {
    for (const mode_t mode : {0644, 0640, 0604, 0620, 0602, 0660}) {
      const std::string path = writeTemp("open", kHex32 + "\n", mode);
      CHECK(loadKeyFile(path, &key, &error).code == StatusCode::kRefused);
      char octal[8];
      std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(mode));
      INFO(error);
      CHECK(error.find("key file '" + path + "': permissions " + octal + " are too open") == 0);
      CHECK(error.find("chmod 600") != std::string::npos);
      std::remove(path.c_str());
    }
  }
  SECTION("owned by another user") {
    const std::string path = writeTemp("owner", kHex32 + "\n", 0600);
    const uid_t other = ::geteuid() == 0 ? 4242 : 0;
    if (::chown(path.c_str(), other, static_cast<gid_t>(-1)) != 0) {
      WARN("cannot give the file to another user here (not root): skipped");
    } else {
      CHECK(loadKeyFile(path, &key, &error).code == StatusCode::kRefused);
      INFO(error);
      CHECK(error.find(path) != std::string::npos);
      CHECK(error.find("owned by uid " + std::to_string(other)) != std::string::npos);
    }
    std::remove(path.c_str());
  }
  CHECK(key.empty());
  std::remove(private_path.c_str());
  std::remove(read_only.c_str());
}

TEST_CASE("credential:NAME resolves against $CREDENTIALS_DIRECTORY", "[platform_crypto]") {
  std::string path;
  std::string error;
  REQUIRE(resolveKeyFilePath("/etc/fidpose/map.key", &path, &error).ok());
  CHECK(path == "/etc/fidpose/map.key");
  ::unsetenv("CREDENTIALS_DIRECTORY");
  CHECK(resolveKeyFilePath("credential:map-key", &path, &error).code == StatusCode::kInvalidArgument);
  CHECK(error.find("$CREDENTIALS_DIRECTORY is not set") != std::string::npos);
  ::setenv("CREDENTIALS_DIRECTORY", "/run/credentials/fidpose-node.service", 1);
  REQUIRE(resolveKeyFilePath("credential:map-key", &path, &error).ok());
  CHECK(path == "/run/credentials/fidpose-node.service/map-key");
  CHECK_FALSE(resolveKeyFilePath("credential:", &path, &error).ok());
  CHECK_FALSE(resolveKeyFilePath("credential:../etc/shadow", &path, &error).ok());
  ::unsetenv("CREDENTIALS_DIRECTORY");
}

TEST_CASE("a key file that cannot be used gives an error naming it", "[platform_crypto]") {
  HmacKey key;
  std::string error;
  SECTION("missing") {
    CHECK(loadKeyFile("/nonexistent/fidpose.key", &key, &error).code == StatusCode::kIoError);
    CHECK(error.find("/nonexistent/fidpose.key") != std::string::npos);
  }
  SECTION("a directory") { CHECK(loadKeyFile("/tmp", &key, &error).code == StatusCode::kIoError); }
  SECTION("too short") {
    const std::string path = writeTemp("short", "abcd\n", 0600);
    CHECK(loadKeyFile(path, &key, &error).code == StatusCode::kInvalidArgument);
    CHECK(error.find(path) != std::string::npos);
    CHECK(error.find("shorter than 32 bytes") != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("too large") {
    const std::string path = writeTemp("large", std::string(5000, '#'), 0600);
    CHECK(loadKeyFile(path, &key, &error).code == StatusCode::kCapacityExceeded);
    std::remove(path.c_str());
  }
  CHECK(key.empty());
}
