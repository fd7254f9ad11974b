// SPDX-License-Identifier: Apache-2.0
// Bad bytes of every kind are refused with a reason, without crashing and without decode sizing a vector
// from a lying count; a message that does not fit the encode buffer fails cleanly.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

#include "platform/lcm/fixed_encoder.hpp"
#include "test_messages.hpp"

using namespace fidpose;
using namespace fidpose::platform;

namespace {

constexpr std::size_t kLimit = 1u << 20;

void putInt32(std::vector<std::uint8_t>* bytes, std::size_t offset, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) (*bytes)[offset + k] = static_cast<std::uint8_t>(v >> (24 - 8 * k));
}

template <typename Msg>
Status decodeBytes(const std::vector<std::uint8_t>& bytes, Msg* out, std::size_t limit = kLimit) {
  return decodeChecked(std::span<const std::uint8_t>(bytes.data(), bytes.size()), limit, out);
}

// Every proper prefix of a valid encoding is refused.
template <typename Msg>
void checkTruncationsRefused(const Msg& msg) {
  const std::vector<std::uint8_t> wire = test::encodeToVector(msg);
  for (std::size_t n = 0; n < wire.size(); ++n) {
    const std::vector<std::uint8_t> cut(wire.begin(), wire.begin() + static_cast<std::ptrdiff_t>(n));
    Msg out{};
    const Status s = decodeBytes(cut, &out);
    INFO("length " << n << " of " << wire.size());
    REQUIRE_FALSE(s.ok());
    REQUIRE(s.detail != nullptr);
  }
  Msg out{};
  CHECK(decodeBytes(wire, &out).ok());  // the full message does decode
  std::vector<std::uint8_t> longer = wire;
  longer.push_back(0);
  CHECK_FALSE(decodeBytes(longer, &out).ok());
}

// Random bytes of many lengths, with a random or a correct fingerprint, never decode into a crash.
// Returns how many were accepted (possible for a fixed-layout type with a correct fingerprint).
template <typename Msg>
int randomBytesAccepted(std::uint32_t seed, bool correct_fingerprint) {
  std::mt19937 rng(seed);
  const std::vector<std::uint8_t> valid_head = test::encodeToVector(Msg{});
  int accepted = 0;
  std::vector<std::size_t> lengths;
  for (std::size_t length = 0; length < 4200; length += 1 + length / 8) lengths.push_back(length);
  // The exact length of the type's smallest message, where only the field checks stand in the way.
  lengths.insert(lengths.end(), 64, valid_head.size());
  for (const std::size_t length : lengths) {
    for (int trial = 0; trial < 4; ++trial) {
      std::vector<std::uint8_t> bytes(length);
      for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
      if (correct_fingerprint) {
        std::copy_n(valid_head.begin(), std::min<std::size_t>(8, length), bytes.begin());
      }
      Msg out{};
      const Status s = decodeBytes(bytes, &out);
      if (s.ok())
        ++accepted;
      else
        REQUIRE(s.detail != nullptr);
    }
  }
  return accepted;
}

}  // namespace

TEST_CASE("truncated messages of every type are refused", "[platform_lcm]") {
  checkTruncationsRefused(test::makePose(1));
  checkTruncationsRefused(test::makeDetections(2, 5));
  checkTruncationsRefused(test::makeHealth(3));
  checkTruncationsRefused(test::makeImage(4, 8, 4, 8));
  checkTruncationsRefused(test::makeMapUpload(5, 2));
  checkTruncationsRefused(test::makeMapAck(6));
}

TEST_CASE("a wrong fingerprint is refused", "[platform_lcm]") {
  SECTION("one flipped bit") {
    std::vector<std::uint8_t> wire = test::encodeToVector(test::makePose(1));
    wire[3] ^= 0x10;
    pose_t out{};
    const Status s = decodeBytes(wire, &out);
    CHECK(s.code == StatusCode::kParseError);
  }
  SECTION("another type's message") {
    const std::vector<std::uint8_t> wire = test::encodeToVector(test::makeHealth(1));
    pose_t pose{};
    CHECK(decodeBytes(wire, &pose).code == StatusCode::kParseError);
    map_upload_t map{};
    CHECK(decodeBytes(wire, &map).code == StatusCode::kParseError);
  }
}

TEST_CASE("random bytes of many lengths are refused without crashing", "[platform_lcm]") {
  CHECK(randomBytesAccepted<pose_t>(11, false) == 0);
  CHECK(randomBytesAccepted<detections_t>(12, false) == 0);
  CHECK(randomBytesAccepted<health_t>(13, false) == 0);
  CHECK(randomBytesAccepted<image_t>(14, false) == 0);
  CHECK(randomBytesAccepted<map_upload_t>(15, false) == 0);
  CHECK(randomBytesAccepted<map_ack_t>(16, false) == 0);
  // With the right fingerprint the body is still random: counts and lengths disagree, so the
  // variable-length types refuse it all.
  CHECK(randomBytesAccepted<image_t>(17, true) == 0);
  CHECK(randomBytesAccepted<map_upload_t>(18, true) == 0);
  randomBytesAccepted<pose_t>(19, true);
  randomBytesAccepted<detections_t>(20, true);
  randomBytesAccepted<map_ack_t>(21, true);
}

TEST_CASE("an image claiming a huge size is refused before decoding", "[platform_lcm]") {
  const image_t img = test::makeImage(1, 16, 8, 16);
  std::vector<std::uint8_t> wire = test::encodeToVector(img);
  const std::size_t count_offset = imageEncodedSize(0) - 4;
  image_t out{};
  SECTION("num_bytes over MAX_BYTES") {
    putInt32(&wire, count_offset, 0x7fffffffu);
    CHECK(decodeBytes(wire, &out).code == StatusCode::kCapacityExceeded);
  }
  SECTION("num_bytes negative") {
    putInt32(&wire, count_offset, 0xfffffff0u);
    CHECK(decodeBytes(wire, &out).code == StatusCode::kParseError);
  }
  SECTION("num_bytes within MAX_BYTES but longer than the message") {
    putInt32(&wire, count_offset, 10'000'000u);
    CHECK(decodeBytes(wire, &out).code == StatusCode::kParseError);
  }
  SECTION("a message longer than the configured limit") {
    CHECK(decodeBytes(wire, &out, wire.size() - 1).code == StatusCode::kCapacityExceeded);
  }
  CHECK(out.data.capacity() == 0);  // nothing was decoded
}

TEST_CASE("an image whose fields disagree is refused after decoding", "[platform_lcm]") {
  image_t img = test::makeImage(1, 16, 8, 16);
  image_t out{};
  SECTION("stride below width") {
    img.width = 20;
    CHECK_FALSE(decodeBytes(test::encodeToVector(img), &out).ok());
  }
  SECTION("num_bytes not stride times height") {
    img.height = 7;
    CHECK_FALSE(decodeBytes(test::encodeToVector(img), &out).ok());
  }
  SECTION("unknown pixel format") {
    img.pixel_format = 9;
    CHECK_FALSE(decodeBytes(test::encodeToVector(img), &out).ok());
  }
}

TEST_CASE("a map upload with a lying marker count is refused before decoding", "[platform_lcm]") {
  std::vector<std::uint8_t> wire = test::encodeToVector(test::makeMapUpload(1, 3));
  const std::size_t count_offset = mapUploadEncodedSize(0) - 32 - 4;
  REQUIRE(lcmWireInt32(wire.data() + count_offset) == 3);  // the count is where the rules look
  map_upload_t out{};
  SECTION("negative") {
    putInt32(&wire, count_offset, 0x80000000u);
    CHECK(decodeBytes(wire, &out).code == StatusCode::kParseError);
  }
  SECTION("over MAX_MARKERS") {
    putInt32(&wire, count_offset, map_upload_t::MAX_MARKERS + 1);
    CHECK(decodeBytes(wire, &out).code == StatusCode::kCapacityExceeded);
  }
  SECTION("more markers than the bytes hold") {
    putInt32(&wire, count_offset, 4);
    CHECK(decodeBytes(wire, &out).code == StatusCode::kParseError);
  }
  CHECK(out.markers.capacity() == 0);
}

TEST_CASE("detections with a count outside the capacity are refused", "[platform_lcm]") {
  detections_t msg = test::makeDetections(1, 3);
  msg.num_markers = detections_t::MAX_MARKERS + 1;
  detections_t out{};
  CHECK_FALSE(decodeBytes(test::encodeToVector(msg), &out).ok());
  msg.num_markers = -1;
  CHECK_FALSE(decodeBytes(test::encodeToVector(msg), &out).ok());
  std::vector<std::uint8_t> buffer(MessageRules<detections_t>::encodedSize());
  CHECK(encodeInto(msg, std::span(buffer)).status.code == StatusCode::kInvalidArgument);
}

TEST_CASE("a map ack without a NUL in its text is refused", "[platform_lcm]") {
  map_ack_t ack = test::makeMapAck(1);
  std::memset(ack.reason_text, 'a', sizeof(ack.reason_text));
  map_ack_t out{};
  CHECK_FALSE(decodeBytes(test::encodeToVector(ack), &out).ok());
}

TEST_CASE("a too small encode buffer fails cleanly", "[platform_lcm]") {
  const pose_t pose = test::makePose(1);
  const std::size_t needed = MessageRules<pose_t>::encodedSize();
  std::vector<std::uint8_t> buffer(needed + 16, 0xab);
  const EncodeResult r = encodeInto(pose, std::span(buffer.data(), needed - 1));
  CHECK(r.status.code == StatusCode::kCapacityExceeded);
  CHECK(r.size == 0);
  CHECK(r.required == needed);
  CHECK(buffer[0] == 0xab);  // refused before writing
  CHECK(encodeInto(pose, std::span(buffer.data(), needed)).size == needed);

  FixedEncoder encoder;
  REQUIRE(encoder.init(100).ok());
  const EncodeResult d = encoder.encode(test::makeDetections(1, 64));
  CHECK(d.status.code == StatusCode::kCapacityExceeded);
  CHECK(d.required == MessageRules<detections_t>::encodedSize());
  CHECK(encoder.bytes().empty());
  CHECK_FALSE(encoder.init(0).ok());
}

TEST_CASE("a message whose count disagrees with its vector is not encoded", "[platform_lcm]") {
  image_t img = test::makeImage(1, 8, 8, 8);
  img.data.resize(10);  // num_bytes still says 64: lcm's encode would read past the vector
  std::vector<std::uint8_t> buffer(4096);
  CHECK(encodeInto(img, std::span(buffer)).status.code == StatusCode::kInvalidArgument);
  map_upload_t map = test::makeMapUpload(1, 3);
  map.markers.pop_back();
  CHECK(encodeInto(map, std::span(buffer)).status.code == StatusCode::kInvalidArgument);
}
