// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runs a synthetic sequence through the tracker and, on the same detections, through the single-frame
// estimator, and accumulates errors, NEES and coverage of both.

#include <Eigen/Cholesky>
#include <random>
#include <vector>

#include "estimate/target_pose.hpp"
#include "geometry/pose_error.hpp"
#include "track/tracker.hpp"
#include "track_sim.hpp"

namespace fidpose::test {

/// Error statistics of one estimator over many frames.
struct ErrorStats {
  int frames = 0;
  double position_sq = 0.0;  ///< sum of |t error|^2, m^2
  double rotation_sq = 0.0;  ///< sum of |rotation error|^2, rad^2
  double nees = 0.0;
  int inside95 = 0;  ///< NEES below the 95 % quantile of chi-square(6)

  void add(const Pose& truth, const Pose& estimate, const Eigen::Matrix<double, 6, 6>& cov) {
    const Eigen::Matrix<double, 6, 1> e = poseError(truth, estimate);
    const double q = e.dot(cov.ldlt().solve(e));
    ++frames;
    position_sq += e.head<3>().squaredNorm();
    rotation_sq += e.tail<3>().squaredNorm();
    nees += q;
    inside95 += q < 12.592;
  }
  void add(const ErrorStats& o) {
    frames += o.frames;
    position_sq += o.position_sq;
    rotation_sq += o.rotation_sq;
    nees += o.nees;
    inside95 += o.inside95;
  }
  [[nodiscard]] double positionRms() const { return std::sqrt(position_sq / frames); }
  [[nodiscard]] double rotationRms() const { return std::sqrt(rotation_sq / frames); }
  [[nodiscard]] double meanNees() const { return nees / frames; }
  [[nodiscard]] double coverage() const { return static_cast<double>(inside95) / frames; }
};

/// Windowed and frame-by-frame statistics of one run; frames where the tracker was not OK are counted.
struct RunStats {
  ErrorStats windowed;
  ErrorStats single;
  int not_ok = 0;
};

inline RunStats runSequence(const std::vector<TruthFrame>& truth, const TrackerConfig& config,
                            double sigma_px, std::uint64_t seed) {
  MarkerMap map;
  makeTrackBoard(&map);
  Tracker tracker;
  TargetPoseEstimator single;
  RunStats stats;
  if (!tracker.init(config, trackCamera(), map).ok() || !single.init(64).ok()) return stats;
  std::mt19937_64 rng(seed);
  for (const TruthFrame& f : truth) {
    const std::vector<MarkerDetection> dets = observe(map, f.T_C_T, sigma_px, &rng);
    TrackOutput out;
    PixelRect roi;
    const bool use_roi = tracker.predictRoi(f.t_us, &roi);
    tracker.update(f.t_us, dets.data(), static_cast<int>(dets.size()), !use_roi, &out);
    TargetPose sp;
    if (out.status != TrackStatus::kOk ||
        !single.estimate(trackCamera(), map, dets.data(), static_cast<int>(dets.size()), &sp).ok()) {
      ++stats.not_ok;
      continue;
    }
    stats.windowed.add(f.T_C_T, out.T_C_T, out.cov);
    stats.single.add(f.T_C_T, sp.refined.T_C_T, sp.refined.cov);
  }
  return stats;
}

}  // namespace fidpose::test
