// SPDX-License-Identifier: Apache-2.0
#include "estimate/marker_pose.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "geometry/so3.hpp"

namespace fidpose {
namespace {

constexpr int kMaxPlanePoints = 4 * 64;

// The homography H mapping plane points (x, y, 1) to normalised image points, by the normalised DLT
// (Hartley): both point sets moved to their centroid and scaled to mean distance sqrt(2), then the
// null vector of the 2n x 9 system.
bool fitHomography(const Eigen::Vector2d* src, const Eigen::Vector2d* dst, int n, Eigen::Matrix3d* H) {
  if (n < 4 || n > kMaxPlanePoints) return false;
  auto normaliser = [&](const Eigen::Vector2d* p) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) c += p[i];
    c /= n;
    double d = 0.0;
    for (int i = 0; i < n; ++i) d += (p[i] - c).norm();
    d /= n;
    const double s = d > 1e-15 ? std::sqrt(2.0) / d : 1.0;
    Eigen::Matrix3d T;
    T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
    return T;
  };
  const Eigen::Matrix3d Ts = normaliser(src);
  const Eigen::Matrix3d Td = normaliser(dst);
  // A^T A accumulated directly (9 x 9), so the system size does not depend on n.
  Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d a = Ts * src[i].homogeneous();
    const Eigen::Vector3d b = Td * dst[i].homogeneous();
    Eigen::Matrix<double, 9, 1> r1, r2;
    r1 << 0, 0, 0, -b.z() * a.x(), -b.z() * a.y(), -b.z() * a.z(), b.y() * a.x(), b.y() * a.y(),
        b.y() * a.z();
    r2 << b.z() * a.x(), b.z() * a.y(), b.z() * a.z(), 0, 0, 0, -b.x() * a.x(), -b.x() * a.y(),
        -b.x() * a.z();
    AtA.noalias() += r1 * r1.transpose() + r2 * r2.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(AtA);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 9, 1> h = eig.eigenvectors().col(0);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  *H = Td.inverse() * Hn * Ts;
  return H->allFinite();
}

// The nearest rotation to M (polar decomposition by SVD), det +1.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace

void markerCorners(double side_m, Eigen::Vector3d corners[4]) {
  const double h = 0.5 * side_m;
  corners[0] = {-h, h, 0.0};
  corners[1] = {h, h, 0.0};
  corners[2] = {h, -h, 0.0};
  corners[3] = {-h, -h, 0.0};
}

bool planarPoseCandidates(const Eigen::Vector2d* plane_xy, const Eigen::Vector2d* normalized, int count,
                          Pose* first, Pose* mirror) {
  Eigen::Matrix3d H;
  if (!fitHomography(plane_xy, normalized, count, &H)) return false;
  // H ~ [r1 r2 t] (Zhang 2000): scale from the first two columns, which are unit vectors.
  const double n1 = H.col(0).norm(), n2 = H.col(1).norm();
  if (n1 < 1e-12 || n2 < 1e-12) return false;
  double lambda = 2.0 / (n1 + n2);
  if (H(2, 2) * lambda < 0.0) lambda = -lambda;  // the plane's origin in front of the camera
  Eigen::Matrix3d M;
  M.col(0) = lambda * H.col(0);
  M.col(1) = lambda * H.col(1);
  M.col(2) = M.col(0).cross(M.col(1));
  const Eigen::Matrix3d R1 = nearestRotation(M);
  const Eigen::Vector3d t1 = lambda * H.col(2);
  if (!R1.allFinite() || !t1.allFinite() || t1.z() <= 0.0) return false;
  *first = makePose(R1, t1);
  // The mirror solution: the plane normal reflected about the line of sight to the points' centroid.
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int i = 0; i < count; ++i) c += plane_xy[i];
  c /= count;
  const Eigen::Vector3d centre_C = R1 * Eigen::Vector3d(c.x(), c.y(), 0.0) + t1;
  const Eigen::Vector3d v = centre_C.normalized();
  const Eigen::Vector3d normal = R1.col(2);
  const Eigen::Vector3d mirrored = 2.0 * normal.dot(v) * v - normal;
  const Eigen::Vector3d axis = normal.cross(mirrored);
  const double s = axis.norm();
  const double angle = std::atan2(s, normal.dot(mirrored));
  const Eigen::Matrix3d Q = s > 1e-12 ? expSO3(axis / s * angle) : Eigen::Matrix3d::Identity();
  // Rotate the plane about its centroid so the centroid stays where it is seen.
  const Eigen::Matrix3d R2 = Q * R1;
  const Eigen::Vector3d t2 = centre_C - R2 * Eigen::Vector3d(c.x(), c.y(), 0.0);
  *mirror = makePose(R2, t2);
  return true;
}

Status estimateMarkerPose(const CameraModel& camera, const MarkerDetection& detection, double side_m,
                          MarkerPose* pose) {
  if (!(side_m > 0.0) || !std::isfinite(side_m)) {
    return Status::failure(StatusCode::kInvalidArgument, "estimateMarkerPose: marker side must be positive");
  }
  ObservationBlock block;
  block.count = 4;
  markerCorners(side_m, block.p_T);
  Eigen::Vector2d plane_xy[4], normalized[4];
  for (int c = 0; c < 4; ++c) {
    block.px[c] = {detection.corners[c].x, detection.corners[c].y};
    plane_xy[c] = block.p_T[c].head<2>();
    Eigen::Vector3d ray;
    if (!camera.unproject(block.px[c], &ray) || ray.z() <= 0.0) {
      return Status::failure(StatusCode::kDegenerate, "estimateMarkerPose: a corner cannot be unprojected");
    }
    normalized[c] = ray.head<2>() / ray.z();
  }
  for (int a = 0; a < 8; ++a) {
    for (int b = 0; b < 8; ++b) block.cov_px2(a, b) = detection.corners_cov_px2[a][b];
  }
  if (!block.whiten()) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "estimateMarkerPose: corner covariance not positive definite");
  }
  Pose first, mirror;
  if (!planarPoseCandidates(plane_xy, normalized, 4, &first, &mirror)) {
    return Status::failure(StatusCode::kDegenerate, "estimateMarkerPose: degenerate corners");
  }
  RefineResult r1, r2;
  const Status s1 = refinePose(camera, &block, 1, first, RefineOptions{}, &r1);
  const Status s2 = refinePose(camera, &block, 1, mirror, RefineOptions{}, &r2);
  if (!s1.ok() && !s2.ok()) return s1;
  *pose = MarkerPose{};
  if (!s2.ok() || (s1.ok() && r1.chi2 <= r2.chi2)) {
    pose->best = r1;
    pose->alternative = r2;
    pose->has_alternative = s2.ok();
  } else {
    pose->best = r2;
    pose->alternative = r1;
    pose->has_alternative = s1.ok();
  }
  // The alternative's offset from the best pose, in the best pose's covariance units (squared).
  double separation2 = INFINITY;
  if (pose->has_alternative) {
    Eigen::Matrix<double, 6, 1> d;
    d.head<3>() = pose->alternative.T_C_T.translation() - pose->best.T_C_T.translation();
    d.tail<3>() = logSO3(pose->alternative.T_C_T.linear() * pose->best.T_C_T.linear().transpose());
    separation2 = d.dot(pose->best.cov.ldlt().solve(d));
  }
  // Two starts can land on the same minimum (within what the refinement's stopping rule leaves, far
  // below a sigma): there is no second solution, the pose sits where the two branches of the planar pair
  // merge. Where the tilt is well determined the cost is still quadratic there and the covariance holds;
  // where the 99.9 % region spans several degrees of rotation the fold makes the cost far from quadratic
  // in the tilt, the errors have heavier tails than the covariance says, and the pose is ambiguous.
  const bool merged = separation2 < kSameMinimumChi2;
  bool fold_unresolved = false;
  if (merged) {
    pose->has_alternative = false;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot(pose->best.cov.bottomRightCorner<3, 3>(),
                                                             Eigen::EigenvaluesOnly);
    fold_unresolved = rot.eigenvalues().maxCoeff() * kReachChi2 > kFoldReachRad * kFoldReachRad;
  }
  pose->chi2_gap = pose->has_alternative ? pose->alternative.chi2 - pose->best.chi2 : INFINITY;
  pose->ambiguous = fold_unresolved || (pose->has_alternative && pose->chi2_gap < kAmbiguityChi2);
  // An unfinished refinement says nothing reliable about which solution is better.
  if (!pose->best.converged || (pose->has_alternative && !pose->alternative.converged))
    pose->ambiguous = true;
  // Where the corners say little about the tilt (a small marker), the best pose's own confidence region
  // can reach the other solution: then the linearised covariance does not describe the error either, and
  // the pose is ambiguous whatever the chi-square gap.
  if (pose->has_alternative && separation2 < kReachChi2) pose->ambiguous = true;
  return Status::success();
}

}  // namespace fidpose
