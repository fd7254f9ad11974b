// SPDX-License-Identifier: Apache-2.0
// The sliding-window estimate on synthetic sequences: at least as accurate as frame by frame, with a
// covariance whose NEES and 95 % coverage are honest; a window of one frame is frame by frame.
#include <catch2/catch.hpp>

#include "track_stats.hpp"

using namespace fidpose;
using namespace fidpose::test;

namespace {

constexpr double kDt = 1.0 / 30.0;
constexpr double kSigmaPx = 0.3;

void checkHonest(const ErrorStats& s) {
  CAPTURE(s.frames, s.meanNees(), s.coverage());
  CHECK(s.meanNees() == Approx(6.0).epsilon(0.10));
  CHECK(s.coverage() >= 0.93);
  CHECK(s.coverage() <= 0.97);
}

}  // namespace

TEST_CASE("on the motion model's own trajectories the window beats frame by frame and stays honest",
          "[track]") {
  TrackerConfig config;
  config.window_frames = 8;
  config.accel_psd = 1e-4;
  config.angular_accel_psd = 1e-4;
  RunStats all;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const RunStats r = runSequence(randomMotion(200, kDt, config.accel_psd, config.angular_accel_psd, seed),
                                   config, kSigmaPx, 100 + seed);
    all.windowed.add(r.windowed);
    all.single.add(r.single);
    all.not_ok += r.not_ok;
  }
  CAPTURE(all.windowed.positionRms(), all.single.positionRms(), all.windowed.rotationRms(),
          all.single.rotationRms());
  CHECK(all.not_ok == 0);
  CHECK(all.windowed.frames >= 4000);
  CHECK(all.windowed.positionRms() <= all.single.positionRms());
  CHECK(all.windowed.rotationRms() <= all.single.rotationRms());
  checkHonest(all.windowed);
  checkHonest(all.single);
}

// Each of the two trajectories with the model's process noise on top (NEES and coverage as for any
// honest estimate), and without it, where the truth moves more smoothly than the model allows for: the
// covariance then includes process noise that never happened and is conservative, never over-confident.
// Each of the two trajectories in 12 stretches of 200 frames with the model's process noise on top (NEES
// and coverage as for any honest estimate), and whole (4 runs of 600 frames) without it, where the truth
// moves more smoothly than the model allows for: the covariance then includes process noise that never
// happened and is conservative, never over-confident.
TEST_CASE("on a gentle turn and a rotation stage the window beats frame by frame and stays honest",
          "[track]") {
  TrackerConfig config;
  config.window_frames = 8;
  config.accel_psd = 1e-4;
  config.angular_accel_psd = 1e-4;
  for (int trajectory = 0; trajectory < 2; ++trajectory) {
    const std::vector<TruthFrame> path = trajectory == 0 ? gentleTurn(2400, kDt) : rotationStage(2400, kDt);
    for (const bool jitter : {true, false}) {
      RunStats all;
      for (std::uint64_t seed = 0; seed < (jitter ? 12u : 4u); ++seed) {
        std::vector<TruthFrame> truth;
        if (jitter) {
          truth.assign(path.begin() + static_cast<long>(200 * seed),
                       path.begin() + static_cast<long>(200 * seed + 200));
          truth = withMotionNoise(truth, config.accel_psd, config.angular_accel_psd, 300 + seed);
        } else {
          truth.assign(path.begin() + static_cast<long>(600 * seed),
                       path.begin() + static_cast<long>(600 * seed + 600));
        }
        const RunStats r = runSequence(truth, config, kSigmaPx, 200 + seed);
        all.windowed.add(r.windowed);
        all.single.add(r.single);
        all.not_ok += r.not_ok;
      }
      CAPTURE(trajectory, jitter, all.windowed.positionRms(), all.single.positionRms(),
              all.windowed.rotationRms(), all.single.rotationRms());
      CHECK(all.not_ok == 0);
      CHECK(all.windowed.positionRms() <= all.single.positionRms());
      CHECK(all.windowed.rotationRms() <= all.single.rotationRms());
      checkHonest(all.single);
      if (jitter) {
        checkHonest(all.windowed);
      } else {
        CAPTURE(all.windowed.meanNees(), all.windowed.coverage());
        CHECK(all.windowed.meanNees() >= 4.5);
        CHECK(all.windowed.meanNees() <= 6.6);
        CHECK(all.windowed.coverage() >= 0.95);
      }
    }
  }
}

TEST_CASE("a window of one frame gives the frame-by-frame estimate", "[track]") {
  MarkerMap map;
  makeTrackBoard(&map);
  TrackerConfig config;
  config.window_frames = 1;
  Tracker tracker;
  TargetPoseEstimator single;
  REQUIRE(tracker.init(config, trackCamera(), map).ok());
  REQUIRE(single.init(64).ok());
  std::mt19937_64 rng(7);
  const std::vector<TruthFrame> truth = gentleTurn(100, kDt);
  double max_dp = 0.0, max_dr = 0.0, max_dcov = 0.0;
  for (const TruthFrame& f : truth) {
    const std::vector<MarkerDetection> dets = observe(map, f.T_C_T, kSigmaPx, &rng);
    TrackOutput out;
    REQUIRE(tracker.update(f.t_us, dets.data(), static_cast<int>(dets.size()), true, &out).ok());
    TargetPose sp;
    REQUIRE(single.estimate(trackCamera(), map, dets.data(), static_cast<int>(dets.size()), &sp).ok());
    REQUIRE(out.status == TrackStatus::kOk);
    CHECK(out.window_frames_used == 1);
    const Eigen::Matrix<double, 6, 1> e = poseError(sp.refined.T_C_T, out.T_C_T);
    max_dp = std::max(max_dp, e.head<3>().norm());
    max_dr = std::max(max_dr, e.tail<3>().norm());
    max_dcov = std::max(max_dcov, (out.cov - sp.refined.cov).norm() / sp.refined.cov.norm());
  }
  CAPTURE(max_dp, max_dr, max_dcov);
  // The single-frame errors are ~1e-4 m and ~1e-4 rad: these are rounding-level differences.
  CHECK(max_dp < 1e-8);
  CHECK(max_dr < 1e-8);
  CHECK(max_dcov < 1e-4);
}
