// SPDX-License-Identifier: Apache-2.0
// The frame ring: FIFO hand-over, the newest frame wins when full (the oldest is evicted and counted),
// returned slots come back to the capture side, close() wakes a waiting consumer; nothing allocates.
#include <catch2/catch.hpp>

#include <thread>

#include "firmware/node/frame_ring.hpp"
#include "support/alloc_counter.hpp"

using namespace fidpose;
using namespace fidpose::node;

namespace {
platform::CapturedFrame frameWith(std::uint64_t seq, int slot) {
  platform::CapturedFrame f;
  f.sequence = seq;
  f.slot = slot;
  return f;
}
}  // namespace

TEST_CASE("the ring refuses capacities out of range", "[firmware_node][ring]") {
  FrameRing ring;
  CHECK_FALSE(ring.init(0).ok());
  CHECK_FALSE(ring.init(65).ok());
  CHECK(ring.init(3).ok());
  CHECK(ring.capacity() == 3);
}

TEST_CASE("the ring hands frames over in order and the newest wins when full", "[firmware_node][ring]") {
  FrameRing ring;
  REQUIRE(ring.init(2).ok());
  platform::CapturedFrame evicted;
  CHECK_FALSE(ring.push(frameWith(1, 0), &evicted));
  CHECK_FALSE(ring.push(frameWith(2, 1), &evicted));
  CHECK(ring.waiting() == 2);
  // Full: the oldest goes, the newest stays.
  REQUIRE(ring.push(frameWith(3, 2), &evicted));
  CHECK(evicted.sequence == 1);
  CHECK(evicted.slot == 0);
  CHECK(ring.dropped() == 1);
  // evictIfFull makes room before an acquire.
  REQUIRE(ring.evictIfFull(&evicted));
  CHECK(evicted.sequence == 2);
  CHECK_FALSE(ring.evictIfFull(&evicted));
  CHECK(ring.dropped() == 2);
  CHECK(ring.pushed() == 3);

  platform::CapturedFrame got;
  REQUIRE(ring.pop(0, &got));
  CHECK(got.sequence == 3);
  CHECK_FALSE(ring.pop(0, &got));  // empty: times out
}

TEST_CASE("slots given back reach the capture side once each", "[firmware_node][ring]") {
  FrameRing ring;
  REQUIRE(ring.init(1).ok());
  int slot = -1;
  CHECK_FALSE(ring.takeReturned(&slot));
  ring.giveBack(4);
  ring.giveBack(5);
  REQUIRE(ring.takeReturned(&slot));
  CHECK(slot == 4);
  REQUIRE(ring.takeReturned(&slot));
  CHECK(slot == 5);
  CHECK_FALSE(ring.takeReturned(&slot));
}

TEST_CASE("close wakes a waiting consumer and stops later pops", "[firmware_node][ring]") {
  FrameRing ring;
  REQUIRE(ring.init(2).ok());
  bool popped = true;
  std::thread consumer([&] {
    platform::CapturedFrame f;
    popped = ring.pop(60'000, &f);
  });
  ring.close();
  consumer.join();  // would hang for a minute if close did not wake it
  CHECK_FALSE(popped);
  platform::CapturedFrame evicted;
  ring.push(frameWith(9, 1), &evicted);
  platform::CapturedFrame f;
  CHECK_FALSE(ring.pop(0, &f));
  REQUIRE(ring.drainWaiting(&f));
  CHECK(f.sequence == 9);
  ring.reopen();
  ring.push(frameWith(10, 2), &evicted);
  CHECK(ring.pop(0, &f));
}

TEST_CASE("the ring allocates nothing after init", "[firmware_node][ring][alloc]") {
  if (!test::allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  FrameRing ring;
  REQUIRE(ring.init(3).ok());
  int popped = 0;
  const test::AllocationScope scope;
  for (int k = 0; k < 10'000; ++k) {
    platform::CapturedFrame evicted;
    ring.evictIfFull(&evicted);
    ring.push(frameWith(static_cast<std::uint64_t>(k), k % 5), &evicted);
    platform::CapturedFrame f;
    if (k % 3 == 0 && ring.pop(0, &f)) {
      ++popped;
      ring.giveBack(f.slot);
      int slot = -1;
      ring.takeReturned(&slot);
    }
  }
  CHECK(scope.count() == 0);
  CHECK(popped > 3000);
  CHECK(ring.dropped() + static_cast<std::uint64_t>(popped) + static_cast<std::uint64_t>(ring.waiting()) ==
        10'000);
}
