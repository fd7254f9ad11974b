// SPDX-License-Identifier: Apache-2.0
#pragma once
// Monte Carlo runs of the whole measurement chain on rendered images: one clean render of a target at a
// known pose, many independent sensor-noise realisations, each through the real detector and the pose
// stage, and the statistics that say whether the reported covariance tells the truth.
//
// The Cramer-Rao bound is computed from the corner noise the detector actually produced, not from what it
// reported: for every marker the sample covariance S_i (8x8, about the mean) of its eight detected corner
// coordinates over the trials in which it was found, and J_i the 8x6 Jacobian of those corners' exact
// projections with respect to the pose error e = [t_true - t; log(R_true R^T)] (DESIGN.md's convention)
// at the true pose (central differences). Markers are independent of one another, so the Fisher
// information is F = sum_i J_i^T S_i^-1 J_i and the bound on the covariance of any unbiased estimator is
// F^-1. The per-axis RMS error of the estimates about the truth (so bias counts against the estimator) is
// compared with sqrt(diag(F^-1)).

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include "camera/camera_model.hpp"
#include "camera/pinhole_radtan.hpp"
#include "detect/detector.hpp"
#include "estimate/marker_pose.hpp"
#include "estimate/target_pose.hpp"
#include "geometry/pose_error.hpp"
#include "geometry/so3.hpp"
#include "image/image_buffer.hpp"
#include "map/grid_board.hpp"
#include "support/render_fixture.hpp"
#include "tools/common/chain/pose_score.hpp"

namespace fidpose::test {

using tools::PoseScore;  // the scoring both honesty harnesses share

/// One case of the honesty tests.
struct HonestyCase {
  bool board = false;     ///< 12-marker grid board (target pose) or one marker (marker pose)
  double distance_m = 1;  ///< camera z of the target's centre
  double tilt_deg = 0;    ///< angle between the target's normal and the optical axis
};

/// What a case's trials measured.
struct HonestyStats {
  int trials = 0;
  int estimated = 0;          ///< trials with a pose
  int ambiguous = 0;          ///< single marker: poses flagged ambiguous
  int confidently_wrong = 0;  ///< truth outside the 99.9 % ellipsoid and the pose not flagged ambiguous
  int ambiguous_wrong = 0;    ///< truth outside the 99.9 % ellipsoid, flagged ambiguous
  int flips = 0;              ///< single marker: the truth nearer (Mahalanobis) the alternative solution
  int confident_flips = 0;    ///< flips outside the reported pose's 99.9 % ellipsoid, not flagged ambiguous
  double mean_nees = 0;       ///< over the estimated trials
  double coverage95 = 0;      ///< fraction of estimated trials with the truth inside the 95 % ellipsoid
  Eigen::Matrix<double, 6, 1> rms_error = Eigen::Matrix<double, 6, 1>::Zero();  ///< per axis, about truth
  Eigen::Matrix<double, 6, 1> crb_sigma = Eigen::Matrix<double, 6, 1>::Zero();  ///< sqrt(diag(F^-1))
  double mean_reported_corner_sigma_px = 0;  ///< RMS of the detector's per-axis corner sigma
  double actual_corner_sigma_px = 0;         ///< RMS per-axis scatter of the corners about their mean
  double corner_bias_px = 0;                 ///< RMS of the corners' mean error (the systematic part)
  int markers_rendered = 0;

  /// The largest ratio RMS error / Cramer-Rao sigma over the six axes.
  [[nodiscard]] double worstRmsOverCrb() const { return (rms_error.array() / crb_sigma.array()).maxCoeff(); }
};

/// The camera of the honesty tests: 1024 x 768, f = 1000 px, no distortion (a 54 x 42 degree field; the
/// board fills most of it at 0.5 m and its markers are 40 px at 2 m), the standard sensor (standardSensor:
/// Gaussian PSF sigma 0.6 px, noise sigma 2 grey levels), rendered 4x supersampled so that edges form as
/// in a camera (the PSF, then the pixel's integration).
inline constexpr int kHonestyWidth = 1024;
inline constexpr int kHonestyHeight = 768;
inline constexpr double kHonestyFocal = 1000.0;
inline PinholeRadtan honestyRenderCamera() {
  return renderCamera(kHonestyWidth, kHonestyHeight, kHonestyFocal);
}
inline CameraModel honestyCamera() {
  return CameraModel::radTan(kHonestyWidth, kHonestyHeight, kHonestyFocal, kHonestyFocal,
                             (kHonestyWidth - 1) / 2.0, (kHonestyHeight - 1) / 2.0);
}

/// The target's pose: facing the camera (its +z toward it), turned 0.15 rad about its normal, tilted by
/// `tilt_deg` about an axis in its plane 30 degrees from its x axis, centred slightly off the optical axis.
inline Pose honestyTargetPose(const HonestyCase& c) {
  const double tilt = c.tilt_deg * M_PI / 180.0;
  const Eigen::Vector3d axis(std::cos(M_PI / 6), std::sin(M_PI / 6), 0.0);
  return makePose(facingRotation(0.15, tilt, axis), Eigen::Vector3d(0.01, -0.005, 1.0) * c.distance_m);
}

/// Board of the board cases: 3 x 4 markers of 6X6_250, side 8 cm, gap 1.6 cm, on a white plate.
inline constexpr double kBoardSide = 0.08;
inline constexpr double kBoardGap = 0.016;
/// The single marker: 6X6_250 id 7, side 10 cm, with a one-cell quiet zone.
inline constexpr double kSingleSide = 0.10;

/// Runs `trials` noise realisations of case `c` with seeds seed, seed + 1, ...
inline HonestyStats runHonestyCase(const HonestyCase& c, int trials, std::uint64_t seed) {
  const PinholeRadtan render_camera = honestyRenderCamera();
  const CameraModel camera = honestyCamera();
  const Pose truth = honestyTargetPose(c);

  MarkerMap map;
  (void)map.init(16);
  if (c.board) {
    (void)makeGridBoard(3, 4, kBoardSide, kBoardGap, DictionaryId::DICT_6X6_250, 0, &map);
  } else {
    (void)map.add(
        MapMarker::coded(DictionaryId::DICT_6X6_250, 7, kSingleSide, Eigen::Isometry3d::Identity()));
  }

  RenderFixture fx;
  RendererLimits limits;
  limits.max_width = kHonestyWidth;
  limits.max_height = kHonestyHeight;
  limits.max_markers = 16;
  limits.max_supersample = 4;
  (void)fx.init(render_camera, limits);
  fx.scene.background.a = 0.45;
  // The board's white plate reaches past its markers; they need no quiet zone of their own.
  if (c.board) addBoardPlate(truth, kBoardSide, kBoardGap, &fx.scene);
  addMapMarkers(map, truth, c.board ? 0.0 : 1.0, &fx.scene);
  RenderParams render;
  render.supersample = 4;
  (void)fx.renderClean(render);

  HonestyStats s;
  s.trials = trials;
  const int n_markers = static_cast<int>(map.size());
  for (const MarkerTruth& t : fx.truth()) s.markers_rendered += t.visible ? 1 : 0;

  // Per marker: exact corners, running sums of the detected corners for their mean and covariance.
  std::vector<Eigen::Matrix<double, 8, 1>> exact(static_cast<std::size_t>(n_markers));
  std::vector<Eigen::Matrix<double, 8, 1>> sum(static_cast<std::size_t>(n_markers),
                                               Eigen::Matrix<double, 8, 1>::Zero());
  std::vector<Eigen::Matrix<double, 8, 8>> sum2(static_cast<std::size_t>(n_markers),
                                                Eigen::Matrix<double, 8, 8>::Zero());
  std::vector<int> found(static_cast<std::size_t>(n_markers), 0);
  for (int i = 0; i < n_markers; ++i) {
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector2d px;
      (void)camera.project(truth * map.cornersT(static_cast<std::size_t>(i))[static_cast<std::size_t>(k)],
                           &px);
      exact[static_cast<std::size_t>(i)].segment<2>(2 * k) = px;
    }
  }

  Detector detector;
  (void)detector.init(DetectorLimits{}, DetectorParams{});
  TargetPoseEstimator estimator;
  (void)estimator.init(16);
  const ImageBuffer& image = fx.image;

  PoseScore score;
  double reported_sigma2 = 0;
  int reported_n = 0;
  for (int trial = 0; trial < trials; ++trial) {
    (void)fx.applySensor(seed + static_cast<std::uint64_t>(trial));
    if (!detector.detect(image.view()).ok()) continue;
    const FixedVector<MarkerDetection>& dets = detector.markers();
    for (const MarkerDetection& d : dets) {
      const int i = map.find(d.kind, d.dictionary, d.id);
      if (i < 0) continue;
      Eigen::Matrix<double, 8, 1> v;
      for (int k = 0; k < 4; ++k) {
        v(2 * k) = d.corners[k].x;
        v(2 * k + 1) = d.corners[k].y;
        reported_sigma2 += d.corner_sigma_px[k] * d.corner_sigma_px[k];
        ++reported_n;
      }
      sum[static_cast<std::size_t>(i)] += v;
      sum2[static_cast<std::size_t>(i)] += v * v.transpose();
      ++found[static_cast<std::size_t>(i)];
    }

    if (c.board) {
      TargetPose tp;
      if (!estimator.estimate(camera, map, dets.data(), static_cast<int>(dets.size()), &tp).ok()) continue;
      score.add(truth, tp.refined.T_C_T, tp.refined.cov);
    } else {
      if (dets.size() != 1 || dets[0].id != 7) continue;
      MarkerPose mp;
      if (!estimateMarkerPose(camera, dets[0], kSingleSide, &mp).ok()) continue;
      score.add(truth, mp);
    }
  }
  s.estimated = score.estimated;
  s.ambiguous = score.ambiguous;
  s.confidently_wrong = score.confidently_wrong;
  s.ambiguous_wrong = score.ambiguous_wrong;
  s.flips = score.flips;
  s.confident_flips = score.confident_flips;
  s.mean_nees = score.meanNees();
  s.coverage95 = score.coverage95();
  s.rms_error = score.rmsError();
  if (reported_n > 0) s.mean_reported_corner_sigma_px = std::sqrt(reported_sigma2 / reported_n);

  // Fisher information of the pose from the actual corner scatter of each marker.
  Eigen::Matrix<double, 6, 6> fisher = Eigen::Matrix<double, 6, 6>::Zero();
  double scatter2 = 0, bias2 = 0;
  int scatter_n = 0;
  for (int i = 0; i < n_markers; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (found[ui] < 10) continue;
    const Eigen::Matrix<double, 8, 1> mean = sum[ui] / found[ui];
    const Eigen::Matrix<double, 8, 8> S = (sum2[ui] - found[ui] * mean * mean.transpose()) / (found[ui] - 1);
    scatter2 += S.trace();
    bias2 += (mean - exact[ui]).squaredNorm();
    scatter_n += 8;
    Eigen::Matrix<double, 8, 6> J;
    for (int a = 0; a < 6; ++a) {
      const double h = 1e-6;
      Eigen::Matrix<double, 8, 1> plus, minus;
      for (int sign : {1, -1}) {
        Eigen::Matrix<double, 6, 1> de = Eigen::Matrix<double, 6, 1>::Zero();
        de(a) = sign * h;
        // The pose whose error from the truth is de: t = t_true - dt, R = exp(-dr) R_true.
        const Pose p = makePose(expSO3(Eigen::Vector3d(-de.tail<3>())) * truth.linear(),
                                truth.translation() - de.head<3>());
        Eigen::Matrix<double, 8, 1>& out = sign > 0 ? plus : minus;
        for (int k = 0; k < 4; ++k) {
          Eigen::Vector2d px;
          (void)camera.project(p * map.cornersT(ui)[static_cast<std::size_t>(k)], &px);
          out.segment<2>(2 * k) = px;
        }
      }
      J.col(a) = (plus - minus) / (2 * h);
    }
    fisher += J.transpose() * S.ldlt().solve(J);
  }
  if (scatter_n > 0) {
    s.actual_corner_sigma_px = std::sqrt(scatter2 / scatter_n);
    s.corner_bias_px = std::sqrt(bias2 / scatter_n);
  }
  s.crb_sigma = fisher.inverse().diagonal().cwiseSqrt();
  return s;
}

}  // namespace fidpose::test
