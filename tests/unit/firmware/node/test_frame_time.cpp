// SPDX-License-Identifier: Apache-2.0
// Frame times off a driver or the wire: the window around the receive time (stamps outside it are
// replaced), any int64 value safe; and the locks the real-time thread shares are priority-inheriting.
#include <catch2/catch.hpp>

#include <pthread.h>

#include <climits>
#include <cstdint>
#include <thread>

#include "core/time_arith.hpp"
#include "firmware/node/frame_ring.hpp"
#include "firmware/node/frame_time.hpp"
#include "firmware/node/node_stats.hpp"
#include "platform/thread/pi_mutex.hpp"

using namespace fidpose;
using namespace fidpose::node;

namespace {

platform::CapturedFrame frameAt(std::int64_t t_capture_us, std::int64_t t_ready_ns) {
  platform::CapturedFrame f;
  f.t_capture_us = t_capture_us;
  f.t_ready_ns = t_ready_ns;
  return f;
}

}  // namespace

TEST_CASE("saturating time arithmetic never overflows", "[firmware_node][time]") {
  CHECK(saturatingSub(INT64_MAX, -1) == INT64_MAX);
  CHECK(saturatingSub(INT64_MIN, 1) == INT64_MIN);
  CHECK(saturatingSub(INT64_MIN, INT64_MAX) == INT64_MIN);
  CHECK(saturatingSub(INT64_MAX, INT64_MIN) == INT64_MAX);
  CHECK(saturatingSub(5, 7) == -2);
  CHECK(saturatingAdd(INT64_MAX, 1) == INT64_MAX);
  CHECK(saturatingAdd(INT64_MIN, -1) == INT64_MIN);
  CHECK(saturatingAdd(-3, 10) == 7);
  CHECK(saturatingMul(INT64_MAX, 1000000) == INT64_MAX);
  CHECK(saturatingMul(INT64_MIN, 1000000) == INT64_MIN);
  CHECK(saturatingMul(-4, 1000000) == -4000000);
  CHECK(secondsBetweenUs(2'500'000, 1'000'000) == 1.5);
  CHECK(secondsBetweenUs(INT64_MAX, INT64_MIN) == Approx(1.8446744e13).epsilon(1e-6));
  CHECK(secondsBetweenUs(INT64_MIN, INT64_MAX) == Approx(-1.8446744e13).epsilon(1e-6));
}

TEST_CASE("a capture stamp outside the window is replaced by the receive time", "[firmware_node][time]") {
  const TimestampWindow window;                     // [receive - 1 s, receive + 10 ms]
  const std::int64_t ready_ns = 5'000'000'000'000;  // 5000 s of uptime
  const std::int64_t receive_us = ready_ns / 1000;
  bool restamped = true;
  SECTION("inside, at both edges, the stamp is kept") {
    for (const std::int64_t t :
         {receive_us, receive_us - 1'000'000, receive_us + 10'000, receive_us - 33'000}) {
      CHECK(frameTimeUs(frameAt(t, ready_ns), window, &restamped) == t);
      CHECK_FALSE(restamped);
    }
  }
  SECTION("outside it, by one microsecond or by anything, the receive time") {
    for (const std::int64_t t : {receive_us - 1'000'001, receive_us + 10'001, receive_us + 3'600'000'000,
                                 receive_us - 3'600'000'000, INT64_MAX, INT64_MIN, std::int64_t{0}}) {
      CHECK(frameTimeUs(frameAt(t, ready_ns), window, &restamped) == receive_us);
      CHECK(restamped);
    }
  }
  SECTION("receive times at the ends of the range do not overflow the window's bounds") {
    CHECK(frameTimeUs(frameAt(INT64_MAX / 1000, INT64_MAX), window, &restamped) == INT64_MAX / 1000);
    CHECK_FALSE(restamped);
    TimestampWindow wide;
    wide.past_us = INT64_MAX;
    wide.future_us = INT64_MAX;
    CHECK(frameTimeUs(frameAt(INT64_MAX, ready_ns), wide, &restamped) == INT64_MAX);  // the bound saturates
    CHECK_FALSE(restamped);
    CHECK(frameTimeUs(frameAt(INT64_MIN + 1, 0), wide, &restamped) == INT64_MIN + 1);
    CHECK_FALSE(restamped);
    CHECK(frameTimeUs(frameAt(INT64_MIN, ready_ns), wide, &restamped) == ready_ns / 1000);
    CHECK(restamped);
  }
  SECTION("disabled (sim: the scene's clock), every stamp is kept") {
    TimestampWindow off;
    off.enabled = false;
    CHECK(frameTimeUs(frameAt(INT64_MIN, ready_ns), off, &restamped) == INT64_MIN);
    CHECK_FALSE(restamped);
  }
}

TEST_CASE("the locks shared with the real-time thread inherit priority", "[firmware_node][realtime]") {
  const platform::PiMutex mutex;
  CHECK(mutex.protocol() == PTHREAD_PRIO_INHERIT);
  const NodeStats stats;
  CHECK(stats.mutex().protocol() == PTHREAD_PRIO_INHERIT);
}

TEST_CASE("the priority-inheritance mutex excludes and its condition variable wakes and times out",
          "[firmware_node][realtime]") {
  platform::PiMutex mutex;
  platform::PiConditionVariable ready;
  int value = 0;
  {
    std::unique_lock<platform::PiMutex> lock(mutex);
    CHECK_FALSE(ready.waitFor(lock, 20, [&] { return value > 0; }));  // times out, lock held again
    CHECK(lock.owns_lock());
  }
  std::thread other([&] {
    const std::lock_guard<platform::PiMutex> lock(mutex);
    value = 1;
    ready.notifyOne();
  });
  {
    std::unique_lock<platform::PiMutex> lock(mutex);
    CHECK(ready.waitFor(lock, 5000, [&] { return value > 0; }));
  }
  other.join();
  std::unique_lock<platform::PiMutex> held(mutex);
  std::thread trier([&] { CHECK_FALSE(mutex.try_lock()); });
  trier.join();
}
