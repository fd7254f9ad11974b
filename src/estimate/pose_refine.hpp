// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "camera/camera_model.hpp"
#include "core/status.hpp"
#include "geometry/pose.hpp"

namespace fidpose {

/// 6x6 covariance of a pose T_a_b in DESIGN.md's convention, order [x y z rx ry rz]: the first three are
/// the position error t_true - t_est in frame a (metres), the last three the rotation vector of
/// R_true * R_est^T in frame a (radians).
using PoseCovariance = Eigen::Matrix<double, 6, 6>;

/// A group of up to four 2D-3D correspondences whose pixel errors share one joint covariance (a marker's
/// corners, whose errors are correlated through the sides they share).
struct ObservationBlock {
  static constexpr int kMaxPoints = 4;
  int count = 0;                    ///< points used, 1..kMaxPoints
  Eigen::Vector3d p_T[kMaxPoints];  ///< points in the target frame T, metres
  Eigen::Vector2d px[kMaxPoints];   ///< observed pixels (OpenCV convention)
  /// Joint covariance of the observed pixels (x0, y0, x1, y1, ...), px^2; the top-left 2 count square
  /// is used.
  Eigen::Matrix<double, 8, 8> cov_px2 = Eigen::Matrix<double, 8, 8>::Identity();
  /// Whitening W with W cov W^T = I (the inverse of cov's Cholesky factor), set by whiten(); refinePose
  /// factors cov itself when it is not set.
  Eigen::Matrix<double, 8, 8> whitening = Eigen::Matrix<double, 8, 8>::Identity();
  bool whitening_ready = false;
  /// The four points are a square marker's corners in order around it (detected corners, not dots):
  /// RefineOptions::fit_edge_shift moves them as their sides move along their normals.
  bool quad = false;

  /// Computes `whitening` from cov_px2 (top-left 2 count square; identity elsewhere) once, so repeated
  /// refinements do not factor it again. False when the covariance is not positive definite.
  bool whiten();
};

/// The default standard deviation of the edge shift's prior (RefineOptions::edge_shift_prior_px), px.
inline constexpr double kEdgeShiftPriorPx = 0.05;

/// How the refinement runs.
struct RefineOptions {
  int max_iterations = 50;
  /// Huber threshold on a block's Mahalanobis distance per degree of freedom (in sigmas): blocks beyond
  /// it are down-weighted, so one bad marker cannot drag the pose.
  double huber_sigmas = 3.0;
  double step_tolerance = 1e-10;  ///< stop when the update's norm (metres + radians) falls below it
  double cost_tolerance = 1e-12;  ///< or when an accepted step lowers the cost by less than this fraction
  /// Also stop when the linearised problem predicts the next step to lower the cost by less than
  /// cost_tolerance (or the step is shorter than step_tolerance), taking that step without evaluating it.
  /// It moves the pose by less than sqrt(cost_tolerance * cost) standard deviations: evaluating it could
  /// only have rounding accept or refuse it, and a refusal sets off a search with ever more damping that
  /// can take many evaluations. The chi2 and covariance are then those evaluated just before the step.
  /// Off by default: two refinements that reach the same minimum then end closer together, which changes
  /// how often a single marker's two starts are found to be one solution (estimate/marker_pose).
  bool stop_on_predicted_decrease = false;
  /// Also fit one edge shift (pixels, positive outwards) common to every quad block: each side of each
  /// marker moves along its normal by it, and each corner with the two sides it joins. An imaging chain
  /// that blurs, sharpens or compresses the image moves every marker's fitted sides alike (blur shrinks a
  /// small marker's dark square, sharpening grows it); a pose fitted without the shift takes that bias
  /// and its covariance does not know it. With two or more markers the shift is told apart from the pose
  /// by the markers' shapes against their spacing; the covariance is the pose's marginal, the shift's
  /// uncertainty included. Needs quad blocks; a single marker's shift is the same as its depth.
  bool fit_edge_shift = false;
  /// The fitted shift's prior: zero-mean Gaussian of this standard deviation (px, > 0). It is wider than
  /// the shifts the imaging-chain matrix measured (|shift| <= 0.041 px, docs/imaging_chains.md), and keeps
  /// a far board, whose markers' shapes tell the shift poorly from its distance, from paying for it.
  double edge_shift_prior_px = kEdgeShiftPriorPx;
};

/// The refined pose and what it rests on.
struct RefineResult {
  Pose T_C_T = Pose::Identity();  ///< the target's pose in the camera frame
  PoseCovariance cov = PoseCovariance::Zero();
  double chi2 = 0.0;      ///< sum of squared whitened residuals (weighted by the robust loss)
  double rms_px = 0.0;    ///< RMS of the pixel residuals of the points in full-weight blocks
  int inlier_blocks = 0;  ///< blocks with full weight at the end
  int points = 0;         ///< points used
  int iterations = 0;
  bool converged = false;
  double edge_shift_px = 0.0;        ///< the fitted edge shift (RefineOptions::fit_edge_shift), else 0
  double edge_shift_sigma_px = 0.0;  ///< its standard deviation, 0 when not fitted
};

/// Levenberg-Marquardt on the reprojection error of `blocks`, starting from `T_init`, each block whitened
/// by its joint pixel covariance, with a Huber loss per block. The covariance is the inverse of the
/// whitened normal matrix at the solution, which is the Cramer-Rao bound of the pose for the corner noise
/// the detector reported: honest to the extent the corner covariances are. Allocation-free.
///
///     RefineResult r;
///     if (refinePose(camera, blocks, n, T_guess, {}, &r).ok()) use(r.T_C_T, r.cov);
/// `block_chi2`, when given (room for block_count values), receives each block's unweighted chi-square at
/// the solution.
Status refinePose(const CameraModel& camera, const ObservationBlock* blocks, int block_count,
                  const Pose& T_init, const RefineOptions& options, RefineResult* result,
                  double* block_chi2 = nullptr);

/// Chi-square and the pixel residuals of `blocks` at a pose (and, for quad blocks, an edge shift as
/// RefineResult::edge_shift_px), without refining (for comparing hypotheses). False when a point is
/// behind the camera.
bool evaluatePose(const CameraModel& camera, const ObservationBlock* blocks, int block_count,
                  const Pose& T_C_T, double* chi2, double* rms_px, double edge_shift_px = 0.0);

/// How each corner of a quad block moves when every side moves outwards along its normal by one pixel
/// (RefineOptions::fit_edge_shift): corner k joins the sides (k-1, k) and (k, k+1) and moves by d with
/// n1.d = n2.d = 1 for their outward unit normals, taken from the observed corners (the shift is small:
/// its direction needs no better). False when the block is no quad or two of its sides are parallel.
bool edgeShiftDirections(const ObservationBlock& blk, Eigen::Vector2d out[4]);

/// The edge shift's prior (zero mean, standard deviation `prior_px`) added at `shift` to its information,
/// its right-hand side (J^T r) and the cost.
void addEdgeShiftPrior(double prior_px, double shift, double* information, double* rhs, double* cost);

}  // namespace fidpose
