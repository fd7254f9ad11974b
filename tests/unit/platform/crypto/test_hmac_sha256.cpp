// SPDX-License-Identifier: Apache-2.0
// HMAC-SHA256 against the published test vectors of RFC 4231 (section 4) and SHA-256 against FIPS 180-4's
// examples; the constant-time comparison.
#include <catch2/catch.hpp>

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "platform/crypto/hmac_sha256.hpp"

using namespace fidpose::platform;

namespace {

std::vector<std::uint8_t> repeated(std::uint8_t byte, std::size_t n) {
  return std::vector<std::uint8_t>(n, byte);
}

std::vector<std::uint8_t> ascii(std::string_view text) { return {text.begin(), text.end()}; }

std::string hex(std::span<const std::uint8_t> bytes) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out;
  for (const std::uint8_t b : bytes) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 15]);
  }
  return out;
}

std::string hmacHex(const std::vector<std::uint8_t>& key, const std::vector<std::uint8_t>& data) {
  Digest256 tag{};
  REQUIRE(hmacSha256(key, data, &tag));
  return hex(tag);
}

}  // namespace

TEST_CASE("HMAC-SHA256 over parts is the HMAC of their concatenation", "[platform_crypto]") {
  // RFC 4231 test case 2 split at every position, and with an empty part.
  const std::vector<std::uint8_t> key = ascii("Jefe");
  const std::vector<std::uint8_t> data = ascii("what do ya want for nothing?");
  for (std::size_t cut = 0; cut <= data.size(); ++cut) {
    const std::array<std::span<const std::uint8_t>, 3> parts{
        std::span<const std::uint8_t>(data).first(cut), std::span<const std::uint8_t>(),
        std::span<const std::uint8_t>(data).subspan(cut)};
    Digest256 tag{};
    REQUIRE(hmacSha256Parts(key, parts, &tag));
    CHECK(hex(tag) == "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  }
}

TEST_CASE("HMAC-SHA256 gives the RFC 4231 test vectors", "[platform_crypto]") {
  SECTION("test case 1: 20-byte key") {
    CHECK(hmacHex(repeated(0x0b, 20), ascii("Hi There")) ==
          "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  }
  SECTION("test case 2: key shorter than the output") {
    CHECK(hmacHex(ascii("Jefe"), ascii("what do ya want for nothing?")) ==
          "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  }
  SECTION("test case 3: combined key and data of 0xaa and 0xdd") {
    CHECK(hmacHex(repeated(0xaa, 20), repeated(0xdd, 50)) ==
          "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe");
  }
  SECTION("test case 4: 25-byte counting key") {
    std::vector<std::uint8_t> key;
    for (std::uint8_t b = 1; b <= 25; ++b) key.push_back(b);
    CHECK(hmacHex(key, repeated(0xcd, 50)) ==
          "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b");
  }
  SECTION("test case 5: output truncated to 128 bits") {
    CHECK(hmacHex(repeated(0x0c, 20), ascii("Test With Truncation")).substr(0, 32) ==
          "a3b6167473100ee06e0c796c2955552b");
  }
  SECTION("test case 6: key larger than the block size") {
    CHECK(hmacHex(repeated(0xaa, 131), ascii("Test Using Larger Than Block-Size Key - Hash Key First")) ==
          "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
  }
  SECTION("test case 7: key and data larger than the block size") {
    const std::string data =
        "This is a test using a larger than block-size key and a larger than block-size data. The key needs "
        "to be hashed before being used by the HMAC algorithm.";
    CHECK(hmacHex(repeated(0xaa, 131), ascii(data)) ==
          "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2");
  }
}

TEST_CASE("SHA-256 gives the FIPS 180-4 example digests", "[platform_crypto]") {
  Digest256 digest{};
  REQUIRE(sha256(ascii("abc"), &digest));
  CHECK(hex(digest) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  REQUIRE(sha256({}, &digest));
  CHECK(hex(digest) == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST_CASE("constant-time comparison tells equal from different bytes and lengths", "[platform_crypto]") {
  const std::vector<std::uint8_t> a = repeated(0x5a, 32);
  std::vector<std::uint8_t> b = a;
  CHECK(constantTimeEqual(a, b));
  b[0] ^= 1;
  CHECK_FALSE(constantTimeEqual(a, b));
  b = a;
  b[31] ^= 0x80;
  CHECK_FALSE(constantTimeEqual(a, b));
  CHECK_FALSE(constantTimeEqual(a, std::span<const std::uint8_t>(a).first(31)));
  CHECK(constantTimeEqual({}, {}));
}
