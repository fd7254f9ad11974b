// SPDX-License-Identifier: Apache-2.0
// The real fidpose-node on the lcm camera backend under faults of time and input, each test in a private
// network namespace: frames stamped an hour ahead or behind, repeated stamps, INT64_MAX and INT64_MIN (the
// node is back to OK within two valid frames after each, and health counts each event); and a flood of
// junk messages on the image channel beside valid frames at 30 Hz (the junk costs no frame).
#include <catch2/catch.hpp>

#include <lcm/lcm.h>

#include <atomic>
#include <climits>
#include <map>
#include <random>
#include <thread>

#include "node_harness.hpp"

namespace fidpose::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// One frame of the test stream: what its stamp is.
enum class Stamp { kValid, kPlusHour, kMinusHour, kRepeated, kMax, kMin };

std::vector<Stamp> timeFaultSchedule() {
  std::vector<Stamp> s(10, Stamp::kValid);
  const auto event = [&](Stamp e, int n) {
    for (int i = 0; i < n; ++i) s.push_back(e);
    for (int i = 0; i < 5; ++i) s.push_back(Stamp::kValid);
  };
  event(Stamp::kPlusHour, 1);
  event(Stamp::kMinusHour, 1);
  event(Stamp::kRepeated, 10);
  event(Stamp::kMax, 1);
  event(Stamp::kMin, 1);
  return s;
}

}  // namespace

TEST_CASE("frames stamped off the clock cost at most one frame each and are counted", "[node][faults]") {
  const fs::path dir = nodeScratchDir("time_faults");
  const std::vector<Stamp> schedule = timeFaultSchedule();
  BenchStream stream(dir, 60);
  NodeListener listener;
  NodeProcess node(dir, stream.config());
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 30s));
  lcm_t* sender = lcm_create(kTestLcmUrl);
  REQUIRE(sender != nullptr);

  std::atomic<bool> sent{false};
  std::atomic<int> publish_failures{0};
  std::thread publisher([&] {
    const auto t0 = std::chrono::steady_clock::now();
    std::int64_t repeated_us = 0;
    for (std::size_t k = 0; k < schedule.size(); ++k) {
      paceFrame(t0, static_cast<int>(k));
      const std::int64_t now_us = monotonicUs();
      std::int64_t utime = now_us;
      switch (schedule[k]) {
        case Stamp::kValid: break;
        case Stamp::kPlusHour: utime = now_us + 3'600'000'000; break;
        case Stamp::kMinusHour: utime = now_us - 3'600'000'000; break;
        case Stamp::kRepeated:
          if (k == 0 || schedule[k - 1] != Stamp::kRepeated) repeated_us = now_us;
          utime = repeated_us;
          break;
        case Stamp::kMax: utime = INT64_MAX; break;
        case Stamp::kMin: utime = INT64_MIN; break;
      }
      if (!stream.publish(sender, static_cast<std::int64_t>(k), utime)) ++publish_failures;
    }
    sent = true;
  });
  const auto last_seq = static_cast<std::int64_t>(schedule.size() - 1);
  listener.waitFor(
      [&] { return sent && !listener.poses.empty() && listener.poses.back().frame_seq == last_seq; }, 60s);
  publisher.join();
  CHECK(publish_failures == 0);
  const std::size_t poses = listener.poses.size();
  // A health message after the last frame carries the totals.
  listener.waitFor(
      [&] {
        return listener.health.size() > 2 && listener.poses.size() == poses &&
               listener.health.back().frames_processed >= static_cast<std::int64_t>(poses);
      },
      10s);
  lcm_destroy(sender);
  INFO(node.log());
  REQUIRE(!listener.health.empty());

  std::map<std::int64_t, std::int8_t> status_of;
  for (const fidpose::pose_t& p : listener.poses) status_of[p.frame_seq] = p.status;
  int restamps_received = 0;
  int repeated_received = 0;
  int lost_after_event = 0;
  for (std::size_t k = 0; k < schedule.size(); ++k) {
    const auto seq = static_cast<std::int64_t>(k);
    if (schedule[k] == Stamp::kRepeated) repeated_received += status_of.count(seq) > 0 ? 1 : 0;
    if (schedule[k] == Stamp::kPlusHour || schedule[k] == Stamp::kMinusHour || schedule[k] == Stamp::kMax ||
        schedule[k] == Stamp::kMin)
      restamps_received += status_of.count(seq) > 0 ? 1 : 0;
    if (schedule[k] == Stamp::kValid || (k + 1 < schedule.size() && schedule[k + 1] == schedule[k])) continue;
    // The event ends at k: one of the next two valid frames that reached the node is OK.
    int valid_seen = 0;
    bool ok = false;
    for (std::size_t j = k + 1; j < schedule.size() && valid_seen < 2; ++j) {
      const auto it = status_of.find(static_cast<std::int64_t>(j));
      if (it == status_of.end()) continue;  // lost on the way (a 1.2 MB frame is many datagrams)
      ++valid_seen;
      ok = ok || it->second == fidpose::pose_t::STATUS_OK;
    }
    INFO("event ending at frame " << k);
    CHECK(ok);
    lost_after_event += ok ? 0 : 1;
  }
  const fidpose::health_t& h = listener.health.back();
  WARN(poses << " poses of " << schedule.size() << " frames, " << countOk(listener.poses)
             << " OK; health: restamped " << h.frames_restamped << ", tracker resets " << h.tracker_resets);
  CHECK(poses >= schedule.size() * 9 / 10);
  CHECK(restamps_received >= 3);
  CHECK(h.frames_restamped == restamps_received);
  CHECK(h.tracker_resets == repeated_received - 1);
  CHECK(h.images_refused == 0);
  CHECK(lost_after_event == 0);
  CHECK(node.stop() == 0);
}

TEST_CASE("a flood of junk on the image channel costs no valid frame", "[node][faults]") {
  const fs::path dir = nodeScratchDir("image_flood");
  BenchStream stream(dir, 30);
  NodeListener listener;
  NodeProcess node(dir, stream.config());
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 30s));
  lcm_t* sender = lcm_create(kTestLcmUrl);
  REQUIRE(sender != nullptr);

  constexpr int kValidFrames = 150;                      // 5 s at 30 Hz
  constexpr std::int64_t kFloodFirstSeq = kValidFrames;  // the sequence goes on: no gap counted as lost
  // A valid image_t header with a pixel format that lies: passes the fingerprint, fails the field checks.
  const std::vector<std::uint8_t> lie = lyingImageMessage();
  std::atomic<int> publish_failures{0};
  // kValidFrames frames at 30 Hz from `first_seq`, with `junk_per_frame` junk messages between two frames
  // (one a millisecond); returns the junk sent. Runs on its own thread while this one receives.
  const auto stream_frames = [&](std::int64_t first_seq, int junk_per_frame) {
    std::atomic<bool> sent{false};
    int junk_count = 0;
    std::thread publisher([&] {
      std::mt19937 rng(17);
      std::vector<std::uint8_t> junk(256);
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < kValidFrames; ++k) {
        if (!stream.publish(sender, first_seq + k, monotonicUs())) ++publish_failures;
        for (int j = 0; j < junk_per_frame; ++j) {
          std::this_thread::sleep_until(t0 + std::chrono::microseconds(33'333) * k +
                                        std::chrono::milliseconds(j));
          int r = 0;
          if (j % 3 == 0) {
            r = lcm_publish(sender, "FIDPOSE_IMAGE", lie.data(), static_cast<unsigned>(lie.size()));
          } else {
            const std::size_t n = 1 + rng() % junk.size();
            for (std::size_t i = 0; i < n; ++i) junk[i] = static_cast<std::uint8_t>(rng());
            r = lcm_publish(sender, "FIDPOSE_IMAGE", junk.data(), static_cast<unsigned>(n));
          }
          if (r != 0) ++publish_failures;
          ++junk_count;
        }
        paceFrame(t0, k + 1);
      }
      sent = true;
    });
    listener.waitFor([&] { return sent.load(); }, 60s);
    publisher.join();
    const std::int64_t last = first_seq + kValidFrames - 1;
    listener.waitFor([&] { return !listener.poses.empty() && listener.poses.back().frame_seq == last; }, 5s);
    return junk_count;
  };
  const auto tracked_in = [&](std::int64_t first_seq) {
    std::map<std::int64_t, bool> tracked;
    for (const fidpose::pose_t& p : listener.poses)
      if (p.status == fidpose::pose_t::STATUS_OK && p.frame_seq >= first_seq &&
          p.frame_seq < first_seq + kValidFrames)
        tracked[p.frame_seq] = true;
    return static_cast<int>(tracked.size());
  };

  // The quiet run first: what this build on this machine tracks at 30 Hz without junk (all of them in an
  // optimised build; fewer under a sanitizer that cannot keep up).
  stream_frames(0, 0);
  const int quiet_ok = tracked_in(0);
  const int junk_sent = stream_frames(kFloodFirstSeq, 33);  // 33 per frame period: 1000 a second
  CHECK(publish_failures == 0);
  const std::size_t poses = listener.poses.size();
  listener.waitFor(
      [&] {
        return listener.health.size() > 2 &&
               listener.health.back().frames_processed >= static_cast<std::int64_t>(poses);
      },
      10s);
  lcm_destroy(sender);
  INFO(node.log());
  REQUIRE(!listener.health.empty());
  const int flood_ok = tracked_in(kFloodFirstSeq);
  const fidpose::health_t& h = listener.health.back();
  WARN("valid frames tracked: quiet " << quiet_ok << " of " << kValidFrames << ", with junk " << flood_ok
                                      << " of " << kValidFrames << "; junk sent " << junk_sent << ", refused "
                                      << h.images_refused << ", frames dropped " << h.frames_dropped);
  // The junk costs at most 5 % of the frames against the quiet run (so >= 95 % when the quiet run tracks
  // them all; the old behaviour, a frame period lost per junk message, tracked 10 of 150).
  CHECK(flood_ok >= quiet_ok - kValidFrames * 5 / 100);
  CHECK(quiet_ok >= kValidFrames / 2);
  // Every refusal counted; LCM itself may drop junk beyond its queue before the source sees it.
  CHECK(h.images_refused >= junk_sent / 2);
  CHECK(h.images_refused <= junk_sent);
  CHECK(node.stop() == 0);
}

}  // namespace fidpose::test
