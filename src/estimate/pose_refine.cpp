// SPDX-License-Identifier: Apache-2.0
#include "estimate/pose_refine.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "geometry/so3.hpp"

namespace fidpose {
namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat8 = Eigen::Matrix<double, 8, 8>;
using Mat7 = Eigen::Matrix<double, 7, 7>;
using Vec7 = Eigen::Matrix<double, 7, 1>;
/// One block's Jacobian (columns 0..5 the pose, kShiftColumn the edge shift) and residuals (column
/// kResidualColumn), a row per pixel coordinate.
using BlockSystem = Eigen::Matrix<double, 8, 8>;
constexpr int kShiftColumn = 6;
constexpr int kResidualColumn = 7;

// The Cholesky factor L (S = L L^T, lower triangular) of a symmetric 2x2 matrix (lower triangle read) and
// L^-1; false when S is not positive definite.
bool cholesky2(const Eigen::Matrix2d& S, Eigen::Matrix2d* L, Eigen::Matrix2d* L_inv) {
  if (!(S(0, 0) > 0.0)) return false;
  const double l00 = std::sqrt(S(0, 0));
  const double l10 = S(1, 0) / l00;
  const double pivot = S(1, 1) - l10 * l10;
  if (!(pivot > 0.0)) return false;
  const double l11 = std::sqrt(pivot);
  *L << l00, 0.0, l10, l11;
  *L_inv << 1.0 / l00, 0.0, -l10 / (l00 * l11), 1.0 / l11;
  return true;
}

// W = L^-1 for the Cholesky factor L (cov = L L^T) of the top-left 2 count square of `cov` (lower triangle
// read), identity elsewhere; W r whitens the residuals. False when that square is not positive definite.
// Computed in 2x2 blocks, one per pair of points (fixed-size arithmetic; Eigen's general LLT and triangular
// solve cost several times more at this size).
bool whiteningOf(const Mat8& cov, int count, Mat8* W) {
  Eigen::Matrix2d L[4][4], L_inv[4];  // blocks of L on and below the diagonal; inverses of the diagonal ones
  for (int j = 0; j < count; ++j) {
    Eigen::Matrix2d S = cov.block<2, 2>(2 * j, 2 * j);
    for (int k = 0; k < j; ++k) S.noalias() -= L[j][k] * L[j][k].transpose();
    if (!cholesky2(S, &L[j][j], &L_inv[j])) return false;
    for (int i = j + 1; i < count; ++i) {
      Eigen::Matrix2d B = cov.block<2, 2>(2 * i, 2 * j);
      for (int k = 0; k < j; ++k) B.noalias() -= L[i][k] * L[j][k].transpose();
      L[i][j].noalias() = B * L_inv[j].transpose();
    }
  }
  // Forward substitution L W = I by blocks: W_jj = L_jj^-1, W_ij = -L_ii^-1 sum_{k=j}^{i-1} L_ik W_kj.
  W->setIdentity();
  for (int j = 0; j < count; ++j) {
    W->block<2, 2>(2 * j, 2 * j) = L_inv[j];
    for (int i = j + 1; i < count; ++i) {
      Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
      for (int k = j; k < i; ++k) sum.noalias() += L[i][k] * W->block<2, 2>(2 * k, 2 * j);
      W->block<2, 2>(2 * i, 2 * j).noalias() = -L_inv[i] * sum;
    }
  }
  return W->allFinite();
}

// The whitening of a block: its own when whiten() prepared it, else factored into `scratch` now.
const Mat8* blockWhitening(const ObservationBlock& blk, Mat8* scratch) {
  if (blk.whitening_ready) return &blk.whitening;
  return whiteningOf(blk.cov_px2, blk.count, scratch) ? scratch : nullptr;
}

// One block at T, one row per pixel coordinate: the residuals r = px - project(T p) - shift g (g the
// corners' edge-shift directions of a quad block when `shifted`, else no shift) in column kResidualColumn
// of `A` and, when `with_jacobian`, the Jacobian of the projections in columns 0..5, for the left
// perturbation in the camera frame p_C(delta) = exp(dtheta) R p + t + dt (the residuals move by -J delta),
// and g in column kShiftColumn. Rows past 2 count are zero. False when a point is not in front of the
// camera.
bool linearise(const CameraModel& camera, const ObservationBlock& blk, const Pose& T, bool shifted,
               double shift, bool with_jacobian, BlockSystem* A, double* px2) {
  A->setZero();
  *px2 = 0.0;
  Eigen::Vector2d grow[4];
  const bool quad_shift = shifted && edgeShiftDirections(blk, grow);
  for (int i = 0; i < blk.count; ++i) {
    const Eigen::Vector3d Rp = T.linear() * blk.p_T[i];
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, 3> J_p;
    if (!camera.project(Rp + T.translation(), &px, with_jacobian ? &J_p : nullptr)) return false;
    Eigen::Vector2d r = blk.px[i] - px;
    if (quad_shift) {
      r -= shift * grow[i];
      if (with_jacobian) A->block<2, 1>(2 * i, kShiftColumn) = grow[i];
    }
    A->block<2, 1>(2 * i, kResidualColumn) = r;
    *px2 += r.squaredNorm();
    if (with_jacobian) {
      // d px / d dtheta = -J_p [Rp]x, whose rows are (Rp x J_p_row)^T.
      A->block<2, 3>(2 * i, 0) = J_p;
      A->block<1, 3>(2 * i, 3) = Rp.cross(J_p.row(0).transpose()).transpose();
      A->block<1, 3>(2 * i + 1, 3) = Rp.cross(J_p.row(1).transpose()).transpose();
    }
  }
  return true;
}

// W A with W lower triangular, by pairs of W's columns (columns 2j and 2j + 1 are zero above row 2j). Rows
// past 2 count are zero in A and the identity in W, so they can be taken along.
BlockSystem whitenRows(const Mat8& W, const BlockSystem& A) {
  BlockSystem Aw;
  Aw.noalias() = W.leftCols<2>() * A.topRows<2>();
  Aw.bottomRows<6>().noalias() += W.block<6, 2>(2, 2) * A.middleRows<2>(2);
  Aw.bottomRows<4>().noalias() += W.block<4, 2>(4, 4) * A.middleRows<2>(4);
  Aw.bottomRows<2>().noalias() += W.block<2, 2>(6, 6) * A.middleRows<2>(6);
  return Aw;
}

// One block at T: its whitening (W, possibly pointing into `scratch`), its rows [J r] (the Jacobian only
// when asked) and its squared pixel residuals. False when the block's point count is out of range, its
// covariance is not positive definite or a point is behind the camera.
bool prepareBlock(const CameraModel& camera, const ObservationBlock& blk, const Pose& T, bool shifted,
                  double shift, bool with_jacobian, Mat8* scratch, const Mat8** W, BlockSystem* A,
                  double* block_px2) {
  if (blk.count < 1 || blk.count > ObservationBlock::kMaxPoints) return false;
  *W = blockWhitening(blk, scratch);
  return *W != nullptr && linearise(camera, blk, T, shifted, shift, with_jacobian, A, block_px2);
}

// Normal equations of the whitened, robustly weighted problem at (T, shift): the pose's six parameters,
// and the edge shift's seventh with its prior when `shifted` (else its row and column are zero). False
// when a point is behind the camera or a block's covariance is not positive definite.
bool normalEquations(const CameraModel& camera, const ObservationBlock* blocks, int block_count,
                     const Pose& T, bool shifted, double shift, double shift_prior_px, double huber_sigmas,
                     Mat7* H, Vec7* g, double* cost, double* sum_px2, int* points, int* inliers) {
  // Accumulates the lower triangle of [J r]^T [J r] over the whitened, weighted blocks: H = J^T J in the
  // top-left square, g = J^T r below it.
  Mat8 normal = Mat8::Zero();
  const int parameters = shifted ? 7 : 6;
  *cost = 0.0;
  *sum_px2 = 0.0;
  *points = 0;
  *inliers = 0;
  for (int b = 0; b < block_count; ++b) {
    const ObservationBlock& blk = blocks[b];
    const int n = blk.count;
    Mat8 scratch;
    const Mat8* W = nullptr;
    BlockSystem A;
    double block_px2 = 0.0;
    if (!prepareBlock(camera, blk, T, shifted, shift, true, &scratch, &W, &A, &block_px2)) return false;
    const BlockSystem Aw = whitenRows(*W, A);
    const double d2 = Aw.col(kResidualColumn).squaredNorm();
    const double c = huber_sigmas * std::sqrt(2.0 * n);
    const double d = std::sqrt(d2);
    double weight = 1.0;
    if (d > c) {
      weight = c / d;
      *cost += 2.0 * c * d - c * c;
    } else {
      *cost += d2;
      ++*inliers;
      *sum_px2 += block_px2;
      *points += n;
    }
    for (int col = 0; col < parameters; ++col) {
      for (int row = col; row <= kResidualColumn; ++row) {
        if (row < kResidualColumn && row >= parameters) continue;
        normal(row, col) += weight * Aw.col(row).dot(Aw.col(col));
      }
    }
  }
  *H = normal.topLeftCorner<7, 7>().selfadjointView<Eigen::Lower>();
  *g = normal.block<1, 7>(kResidualColumn, 0).transpose();
  if (shifted) addEdgeShiftPrior(shift_prior_px, shift, &(*H)(6, 6), &(*g)(6), cost);
  return true;
}

// Unweighted chi-square of each block at T into `block_chi2`, and of all of them with the pixel residuals'
// squared sum; no Jacobians. False as normalEquations.
bool chiSquare(const CameraModel& camera, const ObservationBlock* blocks, int block_count, const Pose& T,
               bool shifted, double shift, double* chi2, double* sum_px2, int* points, double* block_chi2) {
  *chi2 = 0.0;
  *sum_px2 = 0.0;
  *points = 0;
  for (int b = 0; b < block_count; ++b) {
    const ObservationBlock& blk = blocks[b];
    const int n = blk.count;
    Mat8 scratch;
    const Mat8* W = nullptr;
    BlockSystem A;
    double block_px2 = 0.0;
    if (!prepareBlock(camera, blk, T, shifted, shift, false, &scratch, &W, &A, &block_px2)) return false;
    const double d2 = W->lazyProduct(A.col(kResidualColumn)).squaredNorm();
    if (block_chi2 != nullptr) block_chi2[b] = d2;
    *chi2 += d2;
    *sum_px2 += block_px2;
    *points += n;
  }
  return true;
}

}  // namespace

bool ObservationBlock::whiten() {
  if (count < 1 || count > kMaxPoints) return false;
  whitening_ready = whiteningOf(cov_px2, count, &whitening);
  return whitening_ready;
}

namespace {

Pose applyUpdate(const Pose& T, const Vec6& delta) {
  Pose out = T;
  out.linear() = expSO3(delta.tail<3>()) * T.linear();
  out.translation() = T.translation() + delta.head<3>();
  return out;
}

}  // namespace

Status refinePose(const CameraModel& camera, const ObservationBlock* blocks, int block_count,
                  const Pose& T_init, const RefineOptions& options, RefineResult* result,
                  double* block_chi2) {
  if (blocks == nullptr || block_count < 1) {
    return Status::failure(StatusCode::kInvalidArgument, "refinePose: no observations");
  }
  int total_points = 0;
  for (int b = 0; b < block_count; ++b) total_points += blocks[b].count;
  if (total_points < 3) return Status::failure(StatusCode::kDegenerate, "refinePose: fewer than 3 points");

  // The edge shift is fitted only where the markers' shapes can tell it from the pose: two quads or more.
  int quads = 0;
  for (int b = 0; b < block_count; ++b) quads += blocks[b].quad && blocks[b].count == 4;
  const bool shifted = options.fit_edge_shift && quads >= 2;
  if (shifted && !(options.edge_shift_prior_px > 0.0 && std::isfinite(options.edge_shift_prior_px)))
    return Status::failure(StatusCode::kInvalidArgument, "refinePose: edge_shift_prior_px must be positive");

  Pose T = T_init;
  double shift = 0.0;
  Mat7 H;
  Vec7 g;
  double cost = 0.0, px2 = 0.0;
  int points = 0, inliers = 0;
  if (!normalEquations(camera, blocks, block_count, T, shifted, shift, options.edge_shift_prior_px,
                       options.huber_sigmas, &H, &g, &cost, &px2, &points, &inliers)) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "refinePose: a point is behind the camera or a block covariance is not positive");
  }
  double lambda = 1e-4;
  bool converged = false;
  int it = 0;
  for (; it < options.max_iterations; ++it) {
    Vec7 delta = Vec7::Zero();
    if (shifted) {
      Mat7 A = H;
      A.diagonal() *= 1.0 + lambda;
      delta = A.ldlt().solve(g);
    } else {
      Mat6 A = H.topLeftCorner<6, 6>();
      A.diagonal() *= 1.0 + lambda;
      delta.head<6>() = A.ldlt().solve(g.head<6>());
    }
    if (!delta.allFinite()) break;
    // Without the shift, the pose's six alone (the same arithmetic as a six-parameter problem).
    const double step = shifted ? delta.norm() : delta.head<6>().norm();
    if (options.stop_on_predicted_decrease) {
      // The linearised problem predicts the step to lower the cost by 2 g.delta - delta^T H delta.
      const double predicted_decrease =
          shifted ? 2.0 * g.dot(delta) - delta.dot(H * delta)
                  : 2.0 * g.head<6>().dot(delta.head<6>()) -
                        delta.head<6>().dot(H.topLeftCorner<6, 6>() * delta.head<6>());
      if (predicted_decrease <= options.cost_tolerance * cost || step < options.step_tolerance) {
        T = applyUpdate(T, delta.head<6>());
        shift += delta(6);
        converged = true;
        ++it;
        break;
      }
    }
    const Pose T_try = applyUpdate(T, delta.head<6>());
    const double shift_try = shift + delta(6);
    Mat7 H_try;
    Vec7 g_try;
    double cost_try = 0.0, px2_try = 0.0;
    int points_try = 0, inliers_try = 0;
    const bool ok =
        normalEquations(camera, blocks, block_count, T_try, shifted, shift_try, options.edge_shift_prior_px,
                        options.huber_sigmas, &H_try, &g_try, &cost_try, &px2_try, &points_try, &inliers_try);
    if (ok && cost_try <= cost) {
      const bool settled = cost - cost_try <= options.cost_tolerance * cost;
      T = T_try;
      shift = shift_try;
      H = H_try;
      g = g_try;
      cost = cost_try;
      px2 = px2_try;
      points = points_try;
      inliers = inliers_try;
      lambda = std::max(lambda * 0.1, 1e-10);
      if (step < options.step_tolerance || settled) {
        converged = true;
        ++it;
        break;
      }
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) {
        converged = true;  // no step lowers the cost: at the minimum to numerical precision
        break;
      }
    }
  }
  if (block_chi2 != nullptr) {
    double chi2_all = 0.0, px2_all = 0.0;
    int points_all = 0;
    chiSquare(camera, blocks, block_count, T, shifted, shift, &chi2_all, &px2_all, &points_all, block_chi2);
  }
  // The pose's covariance: the inverse normal matrix, marginal over the edge shift when it was fitted.
  double shift_variance = 0.0;
  if (shifted) {
    const Eigen::LDLT<Mat7> ldlt(H);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
      return Status::failure(StatusCode::kDegenerate, "refinePose: the pose is not determined by the points");
    }
    const Mat7 inverse = ldlt.solve(Mat7::Identity());
    result->cov = inverse.topLeftCorner<6, 6>();
    shift_variance = inverse(6, 6);
  } else {
    const Eigen::LDLT<Mat6> ldlt(H.topLeftCorner<6, 6>());
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
      return Status::failure(StatusCode::kDegenerate, "refinePose: the pose is not determined by the points");
    }
    result->cov = ldlt.solve(Mat6::Identity());
  }
  result->T_C_T = T;
  result->cov = 0.5 * (result->cov + result->cov.transpose());
  result->chi2 = cost;
  result->points = points;
  result->inlier_blocks = inliers;
  result->rms_px = points > 0 ? std::sqrt(px2 / points) : 0.0;
  result->iterations = it;
  result->converged = converged;
  result->edge_shift_px = shift;
  result->edge_shift_sigma_px = shift_variance > 0.0 ? std::sqrt(shift_variance) : 0.0;
  if (!result->cov.allFinite())
    return Status::failure(StatusCode::kDegenerate, "refinePose: singular normal matrix");
  return Status::success();
}

void addEdgeShiftPrior(double prior_px, double shift, double* information, double* rhs, double* cost) {
  const double w = 1.0 / (prior_px * prior_px);
  *information += w;
  *rhs -= w * shift;
  *cost += w * shift * shift;
}

bool edgeShiftDirections(const ObservationBlock& blk, Eigen::Vector2d out[4]) {
  if (!blk.quad || blk.count != 4) return false;
  const Eigen::Vector2d centre = 0.25 * (blk.px[0] + blk.px[1] + blk.px[2] + blk.px[3]);
  Eigen::Vector2d normal[4];  // of the side from corner k to corner k + 1
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& a = blk.px[k];
    const Eigen::Vector2d& b = blk.px[(k + 1) % 4];
    Eigen::Vector2d n(b.y() - a.y(), a.x() - b.x());
    const double length = n.norm();
    if (!(length > 0.0)) return false;
    n /= length;
    if (n.dot(0.5 * (a + b) - centre) < 0.0) n = -n;
    normal[k] = n;
  }
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& n1 = normal[(k + 3) % 4];
    const Eigen::Vector2d& n2 = normal[k];
    const double det = n1.x() * n2.y() - n1.y() * n2.x();
    if (!(std::abs(det) > 1e-3)) return false;
    out[k] = Eigen::Vector2d(n2.y() - n1.y(), n1.x() - n2.x()) / det;
  }
  return true;
}

bool evaluatePose(const CameraModel& camera, const ObservationBlock* blocks, int block_count,
                  const Pose& T_C_T, double* chi2, double* rms_px, double edge_shift_px) {
  double px2 = 0.0;
  int points = 0;
  const bool shifted = edge_shift_px != 0.0;
  if (!chiSquare(camera, blocks, block_count, T_C_T, shifted, edge_shift_px, chi2, &px2, &points, nullptr))
    return false;
  *rms_px = points > 0 ? std::sqrt(px2 / points) : 0.0;
  return true;
}

}  // namespace fidpose
