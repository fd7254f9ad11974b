// SPDX-License-Identifier: Apache-2.0
#pragma once
// The scoring of the honesty harnesses (tests/unit/estimate/rendered_pose_trials.hpp on the project's
// renderer, chain_trials.hpp on the independent one): each estimate's error about the truth against its
// reported covariance, so that both judge a pose the same way.

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include "estimate/marker_pose.hpp"
#include "geometry/pose.hpp"
#include "geometry/pose_error.hpp"

namespace fidpose::tools {

inline constexpr double kChi2Dof6Q95 = 12.592;
inline constexpr double kChi2Dof6Q999 = 22.458;

/// NEES, coverage, flips and RMS error over a set of estimates.
struct PoseScore {
  int estimated = 0;          ///< estimates scored
  int ambiguous = 0;          ///< single marker: poses flagged ambiguous
  int confidently_wrong = 0;  ///< truth outside the 99.9 % ellipsoid and the pose not flagged ambiguous
  int ambiguous_wrong = 0;    ///< truth outside the 99.9 % ellipsoid, flagged ambiguous
  int flips = 0;              ///< single marker: the truth nearer (Mahalanobis) the alternative solution
  int confident_flips = 0;    ///< flips outside the reported pose's 99.9 % ellipsoid, not flagged ambiguous
  int inside95 = 0;
  double nees_sum = 0.0;
  Eigen::Matrix<double, 6, 1> sq = Eigen::Matrix<double, 6, 1>::Zero();

  /// Scores one estimate and returns its NEES; `flipped` says the truth is nearer its alternative solution.
  double add(const Pose& truth, const Pose& estimate, const PoseCovariance& cov, bool is_ambiguous = false,
             bool flipped = false) {
    const Eigen::Matrix<double, 6, 1> e = poseError(truth, estimate);
    const double q = e.dot(cov.ldlt().solve(e));
    ++estimated;
    ambiguous += is_ambiguous ? 1 : 0;
    nees_sum += q;
    inside95 += q < kChi2Dof6Q95 ? 1 : 0;
    if (q > kChi2Dof6Q999) (is_ambiguous ? ambiguous_wrong : confidently_wrong) += 1;
    flips += flipped ? 1 : 0;
    confident_flips += flipped && !is_ambiguous && q > kChi2Dof6Q999 ? 1 : 0;
    sq += e.cwiseAbs2();
    return q;
  }
  /// Scores a single marker's pose, its flip decided from the alternative solution; returns its NEES.
  double add(const Pose& truth, const MarkerPose& mp) {
    bool flipped = false;
    if (mp.has_alternative) {
      const Eigen::Matrix<double, 6, 1> e_alt = poseError(truth, mp.alternative.T_C_T);
      const Eigen::Matrix<double, 6, 1> e_best = poseError(truth, mp.best.T_C_T);
      flipped =
          e_alt.dot(mp.alternative.cov.ldlt().solve(e_alt)) < e_best.dot(mp.best.cov.ldlt().solve(e_best));
    }
    return add(truth, mp.best.T_C_T, mp.best.cov, mp.ambiguous, flipped);
  }

  [[nodiscard]] double meanNees() const { return estimated > 0 ? nees_sum / estimated : 0.0; }
  [[nodiscard]] double coverage95() const {
    return estimated > 0 ? static_cast<double>(inside95) / estimated : 0.0;
  }
  /// Per-axis RMS error about the truth (bias counts against the estimator).
  [[nodiscard]] Eigen::Matrix<double, 6, 1> rmsError() const {
    return estimated > 0 ? Eigen::Matrix<double, 6, 1>((sq / estimated).cwiseSqrt())
                         : Eigen::Matrix<double, 6, 1>::Zero();
  }
};

}  // namespace fidpose::tools
