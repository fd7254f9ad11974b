// SPDX-License-Identifier: Apache-2.0
// The tracker's frame path allocates nothing: predictRoi and update over tracking, coasting, losing and
// reacquiring.
#include <catch2/catch.hpp>

#include "support/alloc_counter.hpp"
#include "track/tracker.hpp"
#include "track_sim.hpp"

using namespace fidpose;
using namespace fidpose::test;

TEST_CASE("update and predictRoi allocate nothing after init", "[track][alloc]") {
  if (!allocationCountingActive()) {
    WARN("allocation counting inactive (sanitizer build): skipped");
    return;
  }
  MarkerMap map;
  makeTrackBoard(&map);
  for (int window : {1, 8}) {
    TrackerConfig config;
    config.window_frames = window;
    Tracker tracker;
    REQUIRE(tracker.init(config, trackCamera(), map).ok());
    const std::vector<TruthFrame> truth = gentleTurn(300, 1.0 / 30.0);
    std::mt19937_64 rng(9);
    std::vector<std::vector<MarkerDetection>> frames;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      // Visible, then a short and a long occlusion, then a few frames of a single marker.
      const bool hidden = (k >= 100 && k < 103) || (k >= 150 && k < 170);
      frames.push_back(hidden ? std::vector<MarkerDetection>{} : observe(map, truth[k].T_C_T, 0.3, &rng));
      if (k >= 250 && k < 260) frames.back().resize(1);
    }
    int ok = 0, coasting = 0, lost = 0, rois = 0;
    TrackOutput out;
    PixelRect roi;
    const MarkerDetection none{};
    const AllocationScope scope;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      rois += tracker.predictRoi(truth[k].t_us, &roi) ? 1 : 0;
      const MarkerDetection* dets = frames[k].empty() ? &none : frames[k].data();
      tracker.update(truth[k].t_us, dets, static_cast<int>(frames[k].size()), true, &out);
      ok += out.status == TrackStatus::kOk;
      coasting += out.status == TrackStatus::kCoasting;
      lost += out.status == TrackStatus::kLost;
    }
    const std::uint64_t allocations = scope.count();  // before CAPTURE, which allocates
    CAPTURE(window, ok, coasting, lost, rois);
    CHECK(allocations == 0);
    CHECK(ok > 250);
    CHECK(coasting >= 8);
    CHECK(lost >= 10);
  }
}
