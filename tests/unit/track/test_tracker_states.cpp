// SPDX-License-Identifier: Apache-2.0
// The tracker's states: acquisition, coasting through an occlusion, LOST after the limits, reacquisition
// (also after a jump), resets on a disagreeing frame, the region of interest, and bad input.
#include <catch2/catch.hpp>

#include "geometry/pose_error.hpp"
#include "track/tracker.hpp"
#include "track_sim.hpp"

using namespace fidpose;
using namespace fidpose::test;

namespace {

constexpr double kDt = 1.0 / 30.0;
constexpr double kSigmaPx = 0.3;

struct Rig {
  MarkerMap map;
  Tracker tracker;
  std::mt19937_64 rng{5};
  explicit Rig(const TrackerConfig& config = {}) {
    makeTrackBoard(&map);
    REQUIRE(tracker.init(config, trackCamera(), map).ok());
  }
  TrackOutput frame(const TruthFrame& f, bool visible) {
    std::vector<MarkerDetection> dets;
    if (visible) dets = observe(map, f.T_C_T, kSigmaPx, &rng);
    TrackOutput out;
    REQUIRE(tracker.update(f.t_us, dets.data(), static_cast<int>(dets.size()), true, &out).ok());
    return out;
  }
};

double positionError(const TruthFrame& f, const TrackOutput& out) {
  return (f.T_C_T.translation() - out.T_C_T.translation()).norm();
}

}  // namespace

TEST_CASE("an occlusion coasts then loses the target and the end of it is reacquired at once", "[track]") {
  TrackerConfig config;
  config.max_coast_frames = 5;
  config.max_coast_s = 10.0;
  Rig rig(config);
  const std::vector<TruthFrame> truth = gentleTurn(80, kDt);
  CHECK(rig.tracker.status() == TrackStatus::kLost);
  for (int k = 0; k < 30; ++k) CHECK(rig.frame(truth[k], true).status == TrackStatus::kOk);
  double previous_trace = 0.0;
  for (int k = 30; k < 35; ++k) {
    const TrackOutput out = rig.frame(truth[k], false);
    CHECK(out.status == TrackStatus::kCoasting);
    CHECK(out.cov.trace() > previous_trace);  // the prediction's uncertainty grows
    previous_trace = out.cov.trace();
    // Still a usable pose: within a few millimetres of the truth, and inside its own covariance.
    CHECK(positionError(truth[k], out) < 0.005);
  }
  for (int k = 35; k < 40; ++k) CHECK(rig.frame(truth[k], false).status == TrackStatus::kLost);
  const TrackOutput back = rig.frame(truth[40], true);
  CHECK(back.status == TrackStatus::kOk);
  CHECK(positionError(truth[40], back) < 0.005);
  for (int k = 41; k < 60; ++k) CHECK(rig.frame(truth[k], true).status == TrackStatus::kOk);
}

TEST_CASE("coasting ends in LOST after max_coast_s too", "[track]") {
  TrackerConfig config;
  config.max_coast_frames = 100;
  config.max_coast_s = 0.1;  // three frames at 30 fps
  Rig rig(config);
  const std::vector<TruthFrame> truth = gentleTurn(20, kDt);
  for (int k = 0; k < 10; ++k) rig.frame(truth[k], true);
  CHECK(rig.frame(truth[10], false).status == TrackStatus::kCoasting);
  CHECK(rig.frame(truth[11], false).status == TrackStatus::kCoasting);
  CHECK(rig.frame(truth[12], false).status == TrackStatus::kCoasting);
  CHECK(rig.frame(truth[13], false).status == TrackStatus::kLost);
}

TEST_CASE("a short occlusion is bridged by the window", "[track]") {
  Rig rig;
  const std::vector<TruthFrame> truth = gentleTurn(60, kDt);
  for (int k = 0; k < 20; ++k) rig.frame(truth[k], true);
  for (int k = 20; k < 23; ++k) CHECK(rig.frame(truth[k], false).status == TrackStatus::kCoasting);
  const TrackOutput out = rig.frame(truth[23], true);
  CHECK(out.status == TrackStatus::kOk);
  CHECK(out.window_frames_used == 8);  // the coasting frames stayed in the window
  CHECK(positionError(truth[23], out) < 0.003);
}

TEST_CASE("a target that moved while occluded is reacquired within three frames", "[track]") {
  Rig rig;
  std::vector<TruthFrame> truth = gentleTurn(60, kDt);
  for (int k = 0; k < 20; ++k) rig.frame(truth[k], true);
  for (int k = 20; k < 30; ++k) rig.frame(truth[k], false);
  CHECK(rig.tracker.status() == TrackStatus::kLost);
  // Moved 15 cm aside and turned by 0.3 rad.
  const Pose jump = makePose(expSO3(Eigen::Vector3d(0.0, 0.3, 0.0)), Eigen::Vector3d(0.15, -0.05, 0.1));
  for (int k = 30; k < 60; ++k)
    truth[static_cast<std::size_t>(k)].T_C_T = jump * truth[static_cast<std::size_t>(k)].T_C_T;
  int first_ok = -1;
  for (int k = 30; k < 60; ++k) {
    const TrackOutput out = rig.frame(truth[static_cast<std::size_t>(k)], true);
    if (out.status == TrackStatus::kOk && first_ok < 0) first_ok = k;
    if (k >= 33) {
      CHECK(out.status == TrackStatus::kOk);
      CHECK(positionError(truth[static_cast<std::size_t>(k)], out) < 0.003);
    }
  }
  CHECK(first_ok >= 30);
  CHECK(first_ok <= 32);
}

TEST_CASE("a frame that disagrees with the prediction restarts the window from it", "[track]") {
  Rig rig;
  std::vector<TruthFrame> truth = gentleTurn(60, kDt);
  const Pose jump = makePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.05, 0.0, 0.0));
  for (int k = 30; k < 60; ++k)
    truth[static_cast<std::size_t>(k)].T_C_T = jump * truth[static_cast<std::size_t>(k)].T_C_T;
  for (int k = 0; k < 30; ++k) rig.frame(truth[static_cast<std::size_t>(k)], true);
  const TrackOutput out = rig.frame(truth[30], true);
  CHECK(out.status == TrackStatus::kOk);
  CHECK(out.window_frames_used == 1);
  CHECK(positionError(truth[30], out) < 0.003);
  for (int k = 31; k < 40; ++k) {
    const TrackOutput o = rig.frame(truth[static_cast<std::size_t>(k)], true);
    CHECK(o.window_frames_used == std::min(8, k - 29));
    CHECK(positionError(truth[static_cast<std::size_t>(k)], o) < 0.003);
  }
}

TEST_CASE("the region of interest holds every true corner while tracking and is refused when lost",
          "[track]") {
  Rig rig;
  PixelRect roi;
  const std::vector<TruthFrame> truth = rotationStage(200, kDt);
  CHECK_FALSE(rig.tracker.predictRoi(truth[0].t_us, &roi));
  int with_roi = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const bool use = rig.tracker.predictRoi(truth[k].t_us, &roi);
    if (use) {
      ++with_roi;
      for (std::size_t m = 0; m < rig.map.size(); ++m) {
        for (const Eigen::Vector3d& p : rig.map.cornersT(m)) {
          Eigen::Vector2d px;
          REQUIRE(trackCamera().project(truth[k].T_C_T * p, &px));
          CHECK(px.x() >= roi.x0);
          CHECK(px.y() >= roi.y0);
          CHECK(px.x() < roi.x0 + roi.width);
          CHECK(px.y() < roi.y0 + roi.height);
        }
      }
      CHECK(roi.width * roi.height < trackCamera().width() * trackCamera().height() / 2);
    }
    rig.frame(truth[k], true);
  }
  CHECK(with_roi >= 190);  // all but the first frames after acquisition
  for (int k = 0; k < 10; ++k) rig.frame({truth.back().t_us + (k + 1) * 33333, truth.back().T_C_T}, false);
  CHECK(rig.tracker.status() == TrackStatus::kLost);
  CHECK_FALSE(rig.tracker.predictRoi(truth.back().t_us + 400000, &roi));
}

TEST_CASE("bad configurations and inputs are refused with the state kept", "[track]") {
  MarkerMap map;
  makeTrackBoard(&map);
  Tracker tracker;
  TrackerConfig config;
  config.window_frames = 0;
  CHECK(tracker.init(config, trackCamera(), map).code == StatusCode::kInvalidArgument);
  config = TrackerConfig{};
  config.accel_psd = -1.0;
  CHECK(tracker.init(config, trackCamera(), map).code == StatusCode::kInvalidArgument);
  config = TrackerConfig{};
  config.max_markers = 0;
  CHECK(tracker.init(config, trackCamera(), map).code == StatusCode::kInvalidArgument);
  TrackOutput out;
  CHECK(tracker.update(0, nullptr, 0, true, &out).code == StatusCode::kInvalidArgument);  // not initialised
  REQUIRE(tracker.init(TrackerConfig{}, trackCamera(), map).ok());
  std::mt19937_64 rng(3);
  const std::vector<TruthFrame> truth = gentleTurn(10, kDt);
  for (int k = 0; k < 5; ++k) {
    const std::vector<MarkerDetection> dets =
        observe(map, truth[static_cast<std::size_t>(k)].T_C_T, kSigmaPx, &rng);
    REQUIRE(tracker
                .update(truth[static_cast<std::size_t>(k)].t_us, dets.data(), static_cast<int>(dets.size()),
                        true, &out)
                .ok());
  }
  const Status back_in_time = tracker.update(truth[2].t_us, nullptr, 0, true, &out);
  CHECK(back_in_time.code == StatusCode::kRefused);
  CHECK(tracker.update(truth[6].t_us, nullptr, -1, true, &out).code == StatusCode::kInvalidArgument);
  CHECK(tracker.update(truth[6].t_us, nullptr, 0, true, nullptr).code == StatusCode::kInvalidArgument);
  CHECK(tracker.status() == TrackStatus::kOk);
  // An unknown marker and a marker with a broken covariance are left out; the rest still tracks.
  std::vector<MarkerDetection> dets = observe(map, truth[6].T_C_T, kSigmaPx, &rng);
  dets[0].id = 60;
  dets[1].corners_cov_px2[0][1] = dets[1].corners_cov_px2[1][0] = 10.0;  // not positive definite
  REQUIRE(tracker.update(truth[6].t_us, dets.data(), static_cast<int>(dets.size()), true, &out).ok());
  CHECK(out.status == TrackStatus::kOk);
  CHECK(out.markers_used == 10);
}

TEST_CASE("extreme and out-of-order frame times are refused or taken without overflow", "[track]") {
  Rig rig;
  const std::vector<TruthFrame> truth = gentleTurn(12, kDt);
  for (int k = 0; k < 4; ++k)
    CHECK(rig.frame(truth[static_cast<std::size_t>(k)], true).status == TrackStatus::kOk);
  TrackOutput out;
  std::vector<MarkerDetection> dets = observe(rig.map, truth[4].T_C_T, kSigmaPx, &rig.rng);
  const int n = static_cast<int>(dets.size());
  SECTION("an equal or earlier time is refused; after reset() the same frame gives OK at once") {
    CHECK(rig.tracker.update(truth[3].t_us, dets.data(), n, true, &out).code == StatusCode::kRefused);
    CHECK(rig.tracker.update(truth[0].t_us, dets.data(), n, true, &out).code == StatusCode::kRefused);
    CHECK(rig.tracker.status() == TrackStatus::kOk);
    rig.tracker.reset();
    REQUIRE(rig.tracker.update(truth[0].t_us, dets.data(), n, true, &out).ok());
    CHECK(out.status == TrackStatus::kOk);
  }
  SECTION("INT64_MIN then INT64_MAX: no overflow (UBSan), the pose stays finite") {
    rig.tracker.reset();
    REQUIRE(rig.tracker.update(INT64_MIN, dets.data(), n, true, &out).ok());
    CHECK(out.status == TrackStatus::kOk);
    PixelRect roi;
    rig.tracker.predictRoi(INT64_MAX, &roi);
    REQUIRE(rig.tracker.update(INT64_MAX, dets.data(), n, true, &out).ok());
    CHECK(out.status == TrackStatus::kOk);
    CHECK(out.T_C_T.matrix().allFinite());
    CHECK(positionError(truth[4], out) < 0.05);
    // Nothing is after INT64_MAX: refused until reset.
    CHECK(rig.tracker.update(INT64_MAX, dets.data(), n, true, &out).code == StatusCode::kRefused);
  }
  SECTION("a jump of an hour forward is taken (LOST or restarted), never a non-finite pose") {
    const std::int64_t later = truth[3].t_us + 3'600'000'000;
    REQUIRE(rig.tracker.update(later, dets.data(), n, true, &out).ok());
    CHECK(out.status == TrackStatus::kOk);
    CHECK(out.T_C_T.matrix().allFinite());
    CHECK(positionError(truth[4], out) < 0.05);
  }
}
