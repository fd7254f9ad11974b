// SPDX-License-Identifier: Apache-2.0
// The LCM image capture receives image_t frames over LCM inside a private network namespace, checks
// every message on its bytes, refuses hostile ones (counted, with the reason) and keeps working.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <vector>

#include <lcm/lcm.h>

#include "fidpose/image_t.hpp"
#include "platform/capture/lcm_image/image_wire.hpp"
#include "platform/capture/lcm_image/lcm_image_source.hpp"
#include "support/alloc_counter.hpp"
#include "support/private_network.hpp"

using namespace fidpose;
using namespace fidpose::platform;

namespace {

// Loopback multicast inside a network namespace of this process only; never the host's network.
constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";
constexpr const char* kChannel = "TEST_CAPTURE_IMAGE";

fidpose::image_t makeImage(std::int64_t seq, int width, int height, int stride) {
  fidpose::image_t m{};
  m.utime = 1000000 + seq * 33333;
  m.frame_seq = seq;
  m.width = width;
  m.height = height;
  m.stride = stride;
  m.pixel_format = fidpose::image_t::FORMAT_GRAY8;
  m.scale = 1;
  m.num_bytes = stride * height;
  m.data.resize(static_cast<std::size_t>(m.num_bytes));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < stride; ++x)
      m.data[static_cast<std::size_t>(y * stride + x)] =
          static_cast<std::uint8_t>(x < width ? (x * 7 + y * 3 + seq) & 0xff : 0xee);
  return m;
}

std::vector<std::uint8_t> encode(const fidpose::image_t& m) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  REQUIRE(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
  return bytes;
}

bool holdsImage(const CapturedFrame& f, const fidpose::image_t& m) {
  if (f.image.width != m.width || f.image.height != m.height) return false;
  for (int y = 0; y < m.height; ++y)
    if (std::memcmp(f.image.row(y), m.data.data() + static_cast<std::size_t>(y * m.stride),
                    static_cast<std::size_t>(m.width)) != 0)
      return false;
  return true;
}

// Hostile variants of a good message, each with the field at fault.
struct Hostile {
  const char* what;
  std::vector<std::uint8_t> bytes;
};

void putInt32(std::vector<std::uint8_t>* b, std::size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i)
    (*b)[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (24 - 8 * i));
}

std::vector<Hostile> hostileMessages() {
  const std::vector<std::uint8_t> good = encode(makeImage(1, 64, 48, 64));
  std::vector<Hostile> out;
  out.push_back({"truncated", std::vector<std::uint8_t>(good.begin(), good.end() - 100)});
  out.push_back(
      {"shorter than the fixed fields", std::vector<std::uint8_t>(good.begin(), good.begin() + 20)});
  std::vector<std::uint8_t> b = good;
  b[3] ^= 0x5a;
  out.push_back({"fingerprint", b});
  b = good;
  putInt32(&b, 24, 4000);  // width over max_width (and stride < width)
  out.push_back({"width", b});
  b = good;
  putInt32(&b, 28, 0);
  out.push_back({"height", b});
  b = good;
  putInt32(&b, 32, 32);  // stride < width
  out.push_back({"stride", b});
  b = good;
  putInt32(&b, 39, 1 << 30);  // num_bytes lies
  out.push_back({"num_bytes", b});
  b = good;
  putInt32(&b, 28, 24);  // height halved: num_bytes != stride * height
  out.push_back({"stride * height", b});
  b = good;
  b[36] = 7;
  out.push_back({"pixel_format", b});
  return out;
}

}  // namespace

TEST_CASE("image_t bytes are checked field by field", "[platform_capture]") {
  const std::int64_t fp = fidpose::image_t::getHash();
  const fidpose::image_t m = makeImage(9, 64, 48, 80);
  const std::vector<std::uint8_t> good = encode(m);
  ImageWire wire;
  REQUIRE(parseImageWire(good, fp, 640, 480, &wire).ok());
  CHECK(wire.width == 64);
  CHECK(wire.height == 48);
  CHECK(wire.stride == 80);
  CHECK(wire.frame_seq == 9);
  CHECK(wire.utime == m.utime);
  CHECK(wire.pixels == good.data() + kImageWireHeaderBytes);
  CHECK(parseImageWire(good, fp, 63, 480, &wire).code == StatusCode::kParseError);
  for (const Hostile& h : hostileMessages()) {
    INFO(h.what);
    ImageWire untouched;
    const Status s = parseImageWire(h.bytes, fp, 640, 480, &untouched);
    CHECK(s.code == StatusCode::kParseError);
    CHECK(s.detail != nullptr);
    CHECK(untouched.pixels == nullptr);
  }
}

TEST_CASE("bad lcm image source configurations are refused", "[platform_capture]") {
  std::unique_ptr<FrameSource> source;
  LcmImageSourceConfig config;
  config.lcm_url = kUrl;
  config.buffers = 1;
  CHECK(openLcmImageSource(config, &source).code == StatusCode::kInvalidArgument);
  config.buffers = 4;
  config.max_width = 0;
  CHECK(openLcmImageSource(config, &source).code == StatusCode::kInvalidArgument);
  config.max_width = 640;
  config.lcm_url = "nosuchprovider://x";
  CHECK(openLcmImageSource(config, &source).code == StatusCode::kUnavailable);
  CHECK(source == nullptr);
}

TEST_CASE("images round trip over lcm and hostile ones are skipped", "[platform_capture][lcm]") {
  if (!test::enterPrivateNetwork()) {
    WARN("cannot create a private network namespace with loopback multicast (needs root): skipped");
    return;
  }
  LcmImageSourceConfig config;
  config.lcm_url = kUrl;
  config.channel = kChannel;
  config.max_width = 320;
  config.max_height = 240;
  config.buffers = 3;
  std::unique_ptr<FrameSource> source;
  REQUIRE(openLcmImageSource(config, &source).ok());
  auto* lcm_source = dynamic_cast<LcmImageSource*>(source.get());
  REQUIRE(lcm_source != nullptr);
  REQUIRE(source->start().ok());
  lcm_t* sender = lcm_create(kUrl);
  REQUIRE(sender != nullptr);

  CapturedFrame f;
  CHECK(source->acquire(50, &f).code == StatusCode::kTimeout);
  CHECK(source->stats().timeouts == 1);

  SECTION("padded rows arrive as a compact plane with the sender's time and sequence") {
    const fidpose::image_t m = makeImage(5, 300, 240, 304);  // > 64 kB: sent as several datagrams
    const auto bytes = encode(m);
    REQUIRE(lcm_publish(sender, kChannel, bytes.data(), static_cast<unsigned>(bytes.size())) == 0);
    REQUIRE(source->acquire(2000, &f).ok());
    CHECK(holdsImage(f, m));
    CHECK(f.image.stride == 300);
    CHECK(f.t_capture_us == m.utime);
    CHECK(f.sequence == 5);
    CHECK(f.scene_frame == -1);
    source->release(f.slot);
    // A gap in frame_seq counts the frames the sender lost.
    const auto next = encode(makeImage(8, 64, 48, 64));
    REQUIRE(lcm_publish(sender, kChannel, next.data(), static_cast<unsigned>(next.size())) == 0);
    REQUIRE(source->acquire(2000, &f).ok());
    CHECK(f.sequence == 8);
    CHECK(source->stats().source_lost == 2);
    source->release(f.slot);
  }

  SECTION("hostile images are counted and skipped within the same wait and the source goes on") {
    const auto hostile = hostileMessages();
    std::uint64_t sent = 0;
    for (const Hostile& h : hostile) {
      INFO(h.what);
      REQUIRE(lcm_publish(sender, kChannel, h.bytes.data(), static_cast<unsigned>(h.bytes.size())) == 0);
      ++sent;
      // The refusal does not end the wait: it runs to its timeout, and the reason is kept.
      CHECK(source->acquire(300, &f).code == StatusCode::kTimeout);
      CHECK(source->stats().refused == sent);
      CHECK(lcm_source->lastRefusal() != nullptr);
    }
    CHECK(source->stats().errors == hostile.size());
    CHECK(source->stats().frames == 0);
    // Junk ahead of a valid frame: one acquire skips the junk and returns the frame.
    for (const Hostile& h : hostile)
      REQUIRE(lcm_publish(sender, kChannel, h.bytes.data(), static_cast<unsigned>(h.bytes.size())) == 0);
    const fidpose::image_t m = makeImage(2, 320, 240, 320);
    const auto bytes = encode(m);
    REQUIRE(lcm_publish(sender, kChannel, bytes.data(), static_cast<unsigned>(bytes.size())) == 0);
    REQUIRE(source->acquire(2000, &f).ok());
    CHECK(holdsImage(f, m));
    CHECK(source->stats().frames == 1);
    CHECK(source->stats().refused == 2 * hostile.size());
  }

  SECTION("extreme sequence numbers from the wire count no gap by overflow") {
    for (const std::int64_t seq : {INT64_MAX, INT64_MIN, INT64_MIN + 3}) {
      fidpose::image_t m = makeImage(1, 64, 48, 64);
      m.frame_seq = seq;  // only the sequence is extreme (makeImage derives time and pixels from it)
      const auto b = encode(m);
      lcm_source->onMessage(b.data(), b.size());
      REQUIRE(source->acquire(0, &f).ok());
      CHECK(f.sequence == static_cast<std::uint64_t>(seq));
      source->release(f.slot);
    }
    // MAX to MIN is a step back (no gap); MIN to MIN + 3 loses two.
    CHECK(source->stats().source_lost == 2);
  }

  SECTION("frames beyond the free slots replace the oldest queued one") {
    // Messages handed straight to the source, as LCM's dispatch does, without acquire() in between.
    const auto first = encode(makeImage(1, 64, 48, 64));
    lcm_source->onMessage(first.data(), first.size());
    CapturedFrame held;
    REQUIRE(source->acquire(0, &held).ok());
    CHECK(held.sequence == 1);
    for (int k = 2; k <= 4; ++k) {  // two free slots, three frames: frame 2 gives its slot to frame 4
      const auto b = encode(makeImage(k, 64, 48, 64));
      lcm_source->onMessage(b.data(), b.size());
    }
    CHECK(source->stats().source_lost == 1);
    REQUIRE(source->acquire(0, &f).ok());
    CHECK(f.sequence == 3);
    CapturedFrame third;
    CHECK(source->acquire(0, &third).code == StatusCode::kCapacityExceeded);  // 2 held of 3 buffers
    CHECK(holdsImage(held, makeImage(1, 64, 48, 64)));  // the held frames were never overwritten
    CHECK(holdsImage(f, makeImage(3, 64, 48, 64)));
    source->release(held.slot);
    REQUIRE(source->acquire(0, &third).ok());
    CHECK(third.sequence == 4);
    CHECK(holdsImage(third, makeImage(4, 64, 48, 64)));
  }
  lcm_destroy(sender);
}

TEST_CASE("receiving one-datagram images allocates nothing in acquire and release",
          "[platform_capture][lcm][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  if (!test::enterPrivateNetwork()) {
    WARN("cannot create a private network namespace with loopback multicast (needs root): skipped");
    return;
  }
  LcmImageSourceConfig config;
  config.lcm_url = kUrl;
  config.channel = kChannel;
  config.max_width = 160;
  config.max_height = 200;
  std::unique_ptr<FrameSource> source;
  REQUIRE(openLcmImageSource(config, &source).ok());
  REQUIRE(source->start().ok());
  lcm_t* sender = lcm_create(kUrl);
  REQUIRE(sender != nullptr);
  const auto hostile = hostileMessages();
  // Images of one datagram: LCM reassembles a message of several datagrams (> 64 kB) in a buffer its
  // receive thread allocates per message, which is LCM's and not counted here.
  {
    const int width = 160;
    std::vector<std::vector<std::uint8_t>> messages;
    for (int k = 0; k < 20; ++k) messages.push_back(encode(makeImage(k, width, 200, width)));
    // A first frame through, so that LCM's lazily created receive path exists before counting.
    REQUIRE(lcm_publish(sender, kChannel, messages[0].data(), static_cast<unsigned>(messages[0].size())) ==
            0);
    CapturedFrame f;
    REQUIRE(source->acquire(2000, &f).ok());
    source->release(f.slot);

    int frames = 0;
    std::uint64_t allocations = 0;
    for (int k = 1; k < 20; ++k) {
      if (k % 4 == 0) {
        const auto& junk = hostile[static_cast<std::size_t>(k) % hostile.size()].bytes;
        REQUIRE(lcm_publish(sender, kChannel, junk.data(), static_cast<unsigned>(junk.size())) == 0);
      }
      const auto& m = messages[static_cast<std::size_t>(k)];
      REQUIRE(lcm_publish(sender, kChannel, m.data(), static_cast<unsigned>(m.size())) == 0);
      const test::AllocationScope scope;
      const Status s = source->acquire(2000, &f);
      if (s.ok()) {
        ++frames;
        source->release(f.slot);
      }
      allocations += scope.count();
    }
    CHECK(allocations == 0);
    CHECK(frames == 19);
    CHECK(source->stats().refused == 4);
  }
  lcm_destroy(sender);
}
