// The key file: its format, refusal of short, long and malformed keys with the key held kept, and the
// warning about a file others can read.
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

TEST_CASE("a key file loads and warns when others can read it", "[platform_crypto]") {
  HmacKey key;
  std::string error;
  std::string warning;
  const std::string private_path = writeTemp("private", kHex32 + "\n", 0600);
  REQUIRE(loadKeyFile(private_path, &key, &error, &warning).ok());
  CHECK(warning.empty());
  CHECK(key.bytes().size() == 32);

  const std::string open_path = writeTemp("open", kHex32 + "\n", 0644);
  REQUIRE(loadKeyFile(open_path, &key, &error, &warning).ok());
  CHECK(warning.find("readable by group or others") != std::string::npos);
  CHECK(warning.find(open_path) != std::string::npos);
  std::remove(private_path.c_str());
  std::remove(open_path.c_str());
}

TEST_CASE("a key file that cannot be used gives an error naming it", "[platform_crypto]") {
  HmacKey key;
  std::string error;
  std::string warning;
  SECTION("missing") {
    CHECK(loadKeyFile("/nonexistent/fidpose.key", &key, &error, &warning).code == StatusCode::kIoError);
    CHECK(error.find("/nonexistent/fidpose.key") != std::string::npos);
  }
  SECTION("a directory") { CHECK(loadKeyFile("/tmp", &key, &error, &warning).code == StatusCode::kIoError); }
  SECTION("too short") {
    const std::string path = writeTemp("short", "abcd\n", 0600);
    CHECK(loadKeyFile(path, &key, &error, &warning).code == StatusCode::kInvalidArgument);
    CHECK(error.find(path) != std::string::npos);
    CHECK(error.find("shorter than 32 bytes") != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("too large") {
    const std::string path = writeTemp("large", std::string(5000, '#'), 0600);
    CHECK(loadKeyFile(path, &key, &error, &warning).code == StatusCode::kCapacityExceeded);
    std::remove(path.c_str());
  }
  CHECK(key.empty());
}
