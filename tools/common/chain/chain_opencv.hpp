// SPDX-License-Identifier: Apache-2.0
#pragma once
// OpenCV's own pipeline as a baseline for the imaging-chain matrix (chain_trials.hpp), configured as its
// users configure it: cv::aruco::detectMarkers with sub-pixel corner refinement, then cv::solvePnP
// (IPPE_SQUARE on a single marker, ITERATIVE on a board's corners), and a covariance from the
// reprojection residuals, sigma^2 (J^T J)^-1 with sigma^2 = sum of squared residuals / (2n - 6), carried
// into the pose-error convention of geometry/pose_error.hpp ([x y z rx ry rz]) so that pose_score.hpp
// scores it as it scores fidpose's.

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>

#include "estimate/pose_refine.hpp"
#include "geometry/pose.hpp"
#include "geometry/pose_error.hpp"
#include "geometry/so3.hpp"
#include "map/marker_map.hpp"
#include "tools/common/chain/imaging_chain.hpp"

namespace fidpose::tools {

/// One marker of the target as OpenCV found it.
struct OpenCvMarker {
  int map_index = -1;
  std::array<cv::Point2d, 4> corners;  ///< OpenCV's order (TL, TR, BR, BL as printed), pixels
};

/// What OpenCV's pipeline made of one image.
struct OpenCvResult {
  std::vector<OpenCvMarker> markers;  ///< the target's markers found (single: at most one, id 7)
  bool estimated = false;
  Pose T_C_T = Pose::Identity();
  PoseCovariance cov = PoseCovariance::Zero();  ///< of poseError(truth, T_C_T), order [x y z rx ry rz]
  double sigma_px = 0;                          ///< the residual sigma the covariance was scaled by
};

/// The pose x_C = R(rvec) x_T + tvec, i.e. T_C_T, of OpenCV's rvec and tvec.
inline Pose poseOfRvecTvec(const Eigen::Matrix<double, 6, 1>& p) {
  return makePose(expSO3(p.head<3>()), p.tail<3>());
}

/// cv::solvePnP of `image` (pixels) on `object` (target frame) by `method`, and its covariance from the
/// reprojection residuals: sigma^2 (J^T J)^-1 over (rvec, tvec), J = d(pixels)/d(rvec, tvec) from
/// cv::projectPoints, sigma^2 = sum of squared residuals / (2n - 6); then carried into the order and
/// convention of poseError (geometry/pose_error.hpp) by its numeric Jacobian in (rvec, tvec). False
/// without a solution or without redundancy (2n <= 6).
inline bool opencvPnP(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image,
                      const cv::Matx33d& K, const cv::Vec<double, 5>& dist, int method, Pose* T_C_T,
                      PoseCovariance* cov, double* sigma_px) {
  const int n = static_cast<int>(object.size());
  const int dof = 2 * n - 6;
  if (dof <= 0) return false;
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(object, image, cv::Mat(K), cv::Mat(dist), rvec, tvec, false, method)) return false;
  Eigen::Matrix<double, 6, 1> p;  // rvec, tvec
  for (int k = 0; k < 3; ++k) {
    p(k) = rvec.at<double>(k);
    p(3 + k) = tvec.at<double>(k);
  }
  if (!p.allFinite()) return false;

  // The residuals and d(pixels)/d(rvec, tvec): the first 6 columns of cv::projectPoints' Jacobian.
  std::vector<cv::Point2d> projected;
  cv::Mat jac;
  cv::projectPoints(object, rvec, tvec, cv::Mat(K), cv::Mat(dist), projected, jac);
  Eigen::MatrixXd J(2 * n, 6);
  for (int r = 0; r < 2 * n; ++r) {
    for (int c = 0; c < 6; ++c) J(r, c) = jac.at<double>(r, c);
  }
  double ss = 0;
  for (std::size_t k = 0; k < object.size(); ++k) {
    const double ex = image[k].x - projected[k].x, ey = image[k].y - projected[k].y;
    ss += ex * ex + ey * ey;
  }
  const double sigma2 = ss / dof;
  const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(JtJ);
  if (!lu.isInvertible() || !(sigma2 > 0)) return false;
  const Eigen::Matrix<double, 6, 6> cov_p = sigma2 * lu.inverse();

  // Into the pose-error convention: G = d poseError(T(p_hat), T(p)) / dp at p_hat, central differences.
  const Pose T_hat = poseOfRvecTvec(p);
  Eigen::Matrix<double, 6, 6> G;
  for (int c = 0; c < 6; ++c) {
    constexpr double kH = 1e-6;
    Eigen::Matrix<double, 6, 1> dp = Eigen::Matrix<double, 6, 1>::Zero();
    dp(c) = kH;
    G.col(c) =
        (poseError(T_hat, poseOfRvecTvec(p + dp)) - poseError(T_hat, poseOfRvecTvec(p - dp))) / (2 * kH);
  }
  const PoseCovariance C = G * cov_p * G.transpose();
  *cov = 0.5 * (C + C.transpose());
  *T_C_T = T_hat;
  *sigma_px = std::sqrt(sigma2);
  return true;
}

/// OpenCV's detector and pose for a single marker (DICT_6X6_250 id 7 of kChainSingleSide, the map's
/// marker 0) or a board (DICT_4X4_50, the map's markers), through camera `cam` (its K and distortion).
class OpenCvPipeline {
 public:
  OpenCvPipeline(bool board, const MarkerMap& map, const chain::Camera& cam)
      : board_(board), map_(&map), K_(cam.K), dist_(cam.dist) {
    dictionary_ =
        cv::aruco::getPredefinedDictionary(board ? cv::aruco::DICT_4X4_50 : cv::aruco::DICT_6X6_250);
    params_ = cv::aruco::DetectorParameters::create();
    params_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  }

  [[nodiscard]] OpenCvResult run(const cv::Mat& grey) const {
    OpenCvResult out;
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(grey, dictionary_, corners, ids, params_);
    for (std::size_t j = 0; j < ids.size(); ++j) {
      int i = -1;
      if (board_) {
        i = map_->find(DictionaryId::DICT_4X4_50, ids[j]);
      } else if (ids[j] == 7) {
        i = 0;
      }
      if (i < 0) continue;
      // A single marker seen twice (a false duplicate) keeps only the first.
      bool seen = false;
      for (const OpenCvMarker& m : out.markers) seen = seen || m.map_index == i;
      if (seen) continue;
      OpenCvMarker m;
      m.map_index = i;
      for (int k = 0; k < 4; ++k)
        m.corners[static_cast<std::size_t>(k)] = corners[j][static_cast<std::size_t>(k)];
      out.markers.push_back(m);
    }
    if (out.markers.empty()) return out;

    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (const OpenCvMarker& m : out.markers) {
      const std::array<Eigen::Vector3d, 4>& c = map_->cornersT(static_cast<std::size_t>(m.map_index));
      for (std::size_t k = 0; k < 4; ++k) {
        object.emplace_back(c[k].x(), c[k].y(), c[k].z());
        image.push_back(m.corners[k]);
      }
    }
    out.estimated =
        opencvPnP(object, image, K_, dist_, board_ ? cv::SOLVEPNP_ITERATIVE : cv::SOLVEPNP_IPPE_SQUARE,
                  &out.T_C_T, &out.cov, &out.sigma_px);
    return out;
  }

 private:
  bool board_;
  const MarkerMap* map_;
  cv::Matx33d K_;
  cv::Vec<double, 5> dist_;
  cv::Ptr<cv::aruco::Dictionary> dictionary_;
  cv::Ptr<cv::aruco::DetectorParameters> params_;
};

}  // namespace fidpose::tools
