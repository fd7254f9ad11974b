// SPDX-License-Identifier: Apache-2.0
#include "pose/ransac.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "core/random.hpp"
#include "geometry/so3.hpp"

#include "pose/p3p.hpp"

namespace fidpose {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kSampleSize = 3;
constexpr int kLocalOptimizationRounds = 8;  // rounds stop earlier once the inlier set settles
constexpr int kRefineIterations = 3;

// Samples needed so that one of them is all-inlier with probability `confidence` when a sample is
// all-inlier with probability `p_good`: log(1 - confidence) / log(1 - p_good) (Fischler and Bolles 1981).
int samplesForConfidence(double p_good, double confidence, int cap) {
  if (p_good >= 1.0) return 1;
  if (p_good <= 0.0) return cap;
  const double k = std::log(1.0 - confidence) / std::log(1.0 - p_good);
  if (!(k < static_cast<double>(cap))) return cap;
  return std::max(1, static_cast<int>(std::ceil(k)));
}

// The centre of a symmetric group of four corners as a shift-independent unit: the ray through the
// intersection of the image diagonals (great circles through bearings 0-2 and 1-3) and the 3D intersection
// of the diagonals P0-P2, P1-P3 (midpoint of their common perpendicular). False when degenerate.
bool quadCentre(const Correspondence* c, Vector3d* bearing_C, Vector3d* point_T) {
  const Vector3d n02 = c[0].bearing().cross(c[2].bearing());
  const Vector3d n13 = c[1].bearing().cross(c[3].bearing());
  Vector3d d = n02.cross(n13);
  const double dn = d.norm();
  if (!(dn > 1e-12 * n02.norm() * n13.norm())) return false;
  d /= dn;
  if (d.dot(c[0].bearing() + c[1].bearing() + c[2].bearing() + c[3].bearing()) < 0.0) d = -d;
  // Closest points of P0 + a u and P1 + b v.
  const Vector3d p0 = c[0].point(), p1 = c[1].point();
  const Vector3d u = c[2].point() - p0, v = c[3].point() - p1, w = p0 - p1;
  const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v), uw = u.dot(w), vw = v.dot(w);
  const double den = uu * vv - uv * uv;
  if (!(den > 1e-12 * uu * vv)) return false;
  const double a = (uv * vw - vv * uw) / den;
  const double b = (uu * vw - uv * uw) / den;
  *bearing_C = d;
  *point_T = 0.5 * ((p0 + a * u) + (p1 + b * v));
  return true;
}

bool finiteCorrespondence(const Correspondence& c) {
  const double sum = c.bearing_C[0] + c.bearing_C[1] + c.bearing_C[2] + c.pixel.x + c.pixel.y + c.point_T[0] +
                     c.point_T[1] + c.point_T[2] + c.sigma_px;
  return std::isfinite(sum);
}

}  // namespace

Status PoseRansac::init(std::size_t max_correspondences) {
  if (max_correspondences == 0 || max_correspondences > (1u << 20))
    return Status::failure(StatusCode::kInvalidArgument, "RANSAC capacity must be in 1..2^20");
  capacity_ = max_correspondences;
  units_.reset(new Unit[capacity_]);
  groups_.reset(new RansacGroup[capacity_]);
  symmetric_groups_.reset(new int[capacity_]);
  px_.reset(new Vector2d[capacity_]);
  px_ok_.reset(new std::uint8_t[capacity_]);
  best_mask_.reset(new std::uint8_t[capacity_]);
  scored_mask_.reset(new std::uint8_t[capacity_]);
  scored_shift_.reset(new int[capacity_]);
  scored_group_inliers_.reset(new int[capacity_]);
  tangent_.reset(new Eigen::Matrix<double, 2, 3>[capacity_]);
  return Status::success();
}

std::uint64_t PoseRansac::nextRandom() { return splitMix64(rng_state_); }

int PoseRansac::uniformBelow(int n) {
  // Multiply-shift of 32 random bits: bias below n / 2^32, negligible for these sizes.
  return static_cast<int>(((nextRandom() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
}

int PoseRansac::matchedPointIndex(int i) const {
  if (i < 0 || i >= count_) return -1;
  for (int g = 0; g < group_count_; ++g) {
    const RansacGroup& grp = groups_[g];
    if (i >= grp.first && i < grp.first + grp.count)
      return grp.first + (i - grp.first + grp.shift) % grp.count;
  }
  return i;
}

Status PoseRansac::prepare(const Correspondence* correspondences, std::size_t count,
                           const RansacOptions& options) {
  if (capacity_ == 0) return Status::failure(StatusCode::kInvalidArgument, "RANSAC used before init");
  if (count > capacity_)
    return Status::failure(StatusCode::kCapacityExceeded, "more correspondences than the RANSAC capacity");
  if (project_ == nullptr) return Status::failure(StatusCode::kInvalidArgument, "RANSAC projection is null");
  if (count > 0 && correspondences == nullptr)
    return Status::failure(StatusCode::kInvalidArgument, "RANSAC correspondences are null");
  if (!(options.max_iterations >= 1) || !(options.inlier_threshold_sigmas > 0.0) ||
      !std::isfinite(options.inlier_threshold_sigmas) ||
      !(options.confidence > 0.0 && options.confidence < 1.0) || options.min_inliers < 0)
    return Status::failure(StatusCode::kInvalidArgument, "RANSAC options out of range");
  corr_ = correspondences;
  count_ = static_cast<int>(count);
  threshold_sq_ = options.inlier_threshold_sigmas * options.inlier_threshold_sigmas;
  for (int i = 0; i < count_; ++i) {
    const Correspondence& c = corr_[i];
    if (!finiteCorrespondence(c))
      return Status::failure(StatusCode::kInvalidArgument, "a correspondence has a non-finite value");
    if (!(c.sigma_px > 0.0))
      return Status::failure(StatusCode::kInvalidArgument, "a corner sigma is not > 0");
    if (std::abs(c.bearing().squaredNorm() - 1.0) > 2e-6)
      return Status::failure(StatusCode::kInvalidArgument, "a correspondence bearing is not a unit vector");
    const Vector3d b = c.bearing();
    const Vector3d e1 = b.unitOrthogonal();
    tangent_[i].row(0) = e1.transpose();
    tangent_[i].row(1) = b.cross(e1).transpose();
  }
  // Groups: runs of equal `group` (a symmetric group must be flagged on all its corners).
  group_count_ = 0;
  symmetric_group_count_ = 0;
  symmetric_corner_count_ = 0;
  unit_count_ = 0;
  for (int i = 0; i < count_;) {
    int j = i + 1;
    while (j < count_ && corr_[j].group == corr_[i].group) ++j;
    RansacGroup& g = groups_[group_count_];
    g = RansacGroup{};
    g.group = corr_[i].group;
    g.first = i;
    g.count = j - i;
    g.symmetric = corr_[i].symmetric;
    for (int k = i; k < j; ++k)
      if (corr_[k].symmetric != g.symmetric)
        return Status::failure(StatusCode::kInvalidArgument, "a group mixes symmetric and ordered corners");
    if (!g.symmetric) {
      for (int k = i; k < j; ++k) units_[unit_count_++] = Unit{corr_[k].bearing(), corr_[k].point()};
    } else {
      if (g.count >= kSampleSize) {
        symmetric_groups_[symmetric_group_count_++] = group_count_;
        symmetric_corner_count_ += g.count;
      }
      Unit u;
      if (g.count == 4 && quadCentre(&corr_[i], &u.bearing_C, &u.point_T)) units_[unit_count_++] = u;
    }
    ++group_count_;
    i = j;
  }
  if (unit_count_ < kSampleSize && symmetric_group_count_ == 0)
    return Status::failure(StatusCode::kDegenerate, "fewer than three correspondences to sample");
  return Status::success();
}

double PoseRansac::score(const Matrix3d& R, const Vector3d& t, double stop_above, Counts* counts) {
  double cost = 0.0;
  int n_in = 0, n_units = 0, n_sym = 0;
  for (int g = 0; g < group_count_; ++g) {
    const RansacGroup& grp = groups_[g];
    const int first = grp.first, n = grp.count;
    int group_in = 0;
    if (!grp.symmetric) {
      // Corner by corner, giving up as soon as the hypothesis cannot beat `stop_above`.
      double group_cost = 0.0;
      for (int k = first; k < first + n; ++k) {
        const Correspondence& c = corr_[k];
        Vector2d px;
        double e2 = kInfinity;
        if (project_(ctx_, R * c.point() + t, &px) && px.allFinite()) {
          const double dx = px.x() - c.pixel.x, dy = px.y() - c.pixel.y;
          e2 = (dx * dx + dy * dy) / (c.sigma_px * c.sigma_px);
        }
        group_cost += std::min(e2, threshold_sq_);
        if (cost + group_cost > stop_above) return kInfinity;
        const bool in = e2 <= threshold_sq_;
        scored_mask_[k] = in ? 1 : 0;
        group_in += in ? 1 : 0;
      }
      cost += group_cost;
      n_units += group_in;  // each ordered corner is a sampling unit
      scored_shift_[g] = 0;
    } else {
      for (int k = first; k < first + n; ++k) {
        Vector2d px;
        px_ok_[k] = project_(ctx_, R * corr_[k].point() + t, &px) && px.allFinite();
        px_[k] = px;
      }
      // e^2 of image corner k against the projection of 3D point j.
      auto errorSq = [&](int k, int j) {
        if (!px_ok_[j]) return kInfinity;
        const Correspondence& c = corr_[k];
        const double dx = px_[j].x() - c.pixel.x, dy = px_[j].y() - c.pixel.y;
        return (dx * dx + dy * dy) / (c.sigma_px * c.sigma_px);
      };
      int best_shift = 0;
      double best_group_cost = kInfinity;
      for (int s = 0; s < n; ++s) {
        double c = 0.0;
        for (int k = 0; k < n; ++k) c += std::min(errorSq(first + k, first + (k + s) % n), threshold_sq_);
        if (c < best_group_cost) best_group_cost = c, best_shift = s;
      }
      cost += best_group_cost;
      if (cost > stop_above) return kInfinity;
      for (int k = 0; k < n; ++k) {
        const bool in = errorSq(first + k, first + (k + best_shift) % n) <= threshold_sq_;
        scored_mask_[first + k] = in ? 1 : 0;
        group_in += in ? 1 : 0;
      }
      // A symmetric quad's centre is a unit when all four corners are inliers.
      if (n >= kSampleSize) n_sym += group_in;
      if (n == 4 && group_in == 4) ++n_units;
      scored_shift_[g] = best_shift;
    }
    n_in += group_in;
    scored_group_inliers_[g] = group_in;
  }
  counts->inliers = n_in;
  counts->inlier_units = n_units;
  counts->symmetric_inliers = n_sym;
  return cost;
}

void PoseRansac::keepScored() {
  std::copy(scored_mask_.get(), scored_mask_.get() + count_, best_mask_.get());
  for (int g = 0; g < group_count_; ++g) {
    groups_[g].shift = scored_shift_[g];
    groups_[g].inliers = scored_group_inliers_[g];
  }
}

bool PoseRansac::singleGroupSample(int iteration) const {
  return symmetric_group_count_ > 0 && (unit_count_ < kSampleSize || (iteration & 1) != 0);
}

int PoseRansac::samplesNeeded(const Counts& counts, const RansacOptions& options) const {
  const double w_units = unit_count_ > 0 ? static_cast<double>(counts.inlier_units) / unit_count_ : 0.0;
  const double w_sym = symmetric_corner_count_ > 0
                           ? static_cast<double>(counts.symmetric_inliers) / symmetric_corner_count_
                           : 0.0;
  const double p_units = w_units * w_units * w_units, p_sym = w_sym * w_sym * w_sym;
  double p_good = p_units;
  if (symmetric_group_count_ > 0) p_good = unit_count_ < kSampleSize ? p_sym : 0.5 * (p_units + p_sym);
  return samplesForConfidence(p_good, options.confidence, options.max_iterations);
}

int PoseRansac::matchedIndex(int group_index, int k) const {
  const RansacGroup& g = groups_[group_index];
  return g.first + (k - g.first + g.shift) % g.count;
}

bool PoseRansac::refinePose(Matrix3d* R, Vector3d* t) const {
  // Gauss-Newton on r_i = B_i u_i, u_i = p_i / |p_i|, p_i = R X_i + t, with B_i (2x3) an orthonormal basis
  // of the tangent plane at the measured bearing b_i; perturbation R <- exp(dtheta) R, t <- t + dt, so
  // dr/dt = B (I - u u^T) / |p| =: D and dr/dtheta = -D [R X]x, whose rows are (R X x D_row)^T.
  // Uses the inlier mask and shifts of the best hypothesis.
  for (int it = 0; it < kRefineIterations; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    int used = 0;
    for (int gi = 0; gi < group_count_; ++gi) {
      const RansacGroup& grp = groups_[gi];
      for (int k = grp.first; k < grp.first + grp.count; ++k) {
        if (!best_mask_[k]) continue;
        const int j = grp.shift == 0 ? k : matchedIndex(gi, k);
        const Vector3d RX = *R * corr_[j].point();
        const Vector3d p = RX + *t;
        const double pn = p.norm();
        if (!(pn > 0.0)) continue;
        const double inv_pn = 1.0 / pn;
        const Vector3d u = p * inv_pn;
        const Eigen::Matrix<double, 2, 3>& B = tangent_[k];
        const Eigen::Vector2d r = B * u;
        const Eigen::Matrix<double, 2, 3> D = (B - r * u.transpose()) * inv_pn;
        // Rows of J, each contiguous, so that J^T J adds two outer products of whole rows.
        Eigen::Matrix<double, 2, 6, Eigen::RowMajor> J;
        J.block<1, 3>(0, 0) = RX.cross(D.row(0).transpose()).transpose();
        J.block<1, 3>(1, 0) = RX.cross(D.row(1).transpose()).transpose();
        J.rightCols<3>() = D;
        const double w = 1.0 / (corr_[k].sigma_px * corr_[k].sigma_px);
        const Eigen::Matrix<double, 1, 6> a = w * J.row(0), b = w * J.row(1);
        H.noalias() += a.transpose() * J.row(0) + b.transpose() * J.row(1);
        g.noalias() += a.transpose() * r.x() + b.transpose() * r.y();
        ++used;
      }
    }
    if (used < kSampleSize) return false;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(H);
    if (ldlt.info() != Eigen::Success) return false;
    const Eigen::Matrix<double, 6, 1> step = -ldlt.solve(g);
    if (!step.allFinite()) return false;
    *R = expSO3(step.head<3>()) * *R;
    *t += step.tail<3>();
    if (step.squaredNorm() < 1e-20) break;  // converged (radians and metres)
  }
  return true;
}

void PoseRansac::localOptimization(RansacResult* best, int* needed, const RansacOptions& options) {
  const int rounds = std::clamp(options.local_optimization_rounds, 0, kLocalOptimizationRounds);
  for (int round = 0; round < rounds; ++round) {
    const int inliers_before = best->inliers;
    Matrix3d R = best->R_C_T;
    Vector3d t = best->t_C_T;
    if (!refinePose(&R, &t)) return;  // on the best's mask and shifts
    Counts counts;
    const double cost = score(R, t, best->cost, &counts);
    if (!(cost < best->cost)) return;
    const double gain = best->cost - cost;
    best->R_C_T = R;
    best->t_C_T = t;
    best->cost = cost;
    best->inliers = counts.inliers;
    keepScored();
    *needed = std::min(*needed, samplesNeeded(counts, options));
    // Another round only pays when the inlier set changed or the cost (a chi-square) still fell by more
    // than a tenth.
    if (counts.inliers == inliers_before && gain < 0.1) return;
  }
}

void PoseRansac::tryHypotheses(const std::array<Vector3d, 3>& bearings_C,
                               const std::array<Vector3d, 3>& points_T, RansacResult* best, int* needed,
                               const RansacOptions& options) {
  P3PSolutions sols;
  if (!solveP3P(bearings_C, points_T, &sols).ok()) return;
  bool improved = false;
  for (int h = 0; h < sols.count; ++h) {
    const P3PSolution& s = sols.solutions[h];
    Counts counts;
    const double cost = score(s.R_C_T, s.t_C_T, best->cost, &counts);
    if (!(cost < best->cost)) continue;
    best->cost = cost;
    best->R_C_T = s.R_C_T;
    best->t_C_T = s.t_C_T;
    best->inliers = counts.inliers;
    keepScored();
    *needed = std::min(*needed, samplesNeeded(counts, options));
    improved = true;
  }
  // Local optimisation looks for a larger consensus; when every correspondence already agrees there is
  // none to find (the final polish, if asked for, still refines the pose).
  if (improved && best->inliers < count_) localOptimization(best, needed, options);
}

RansacResult PoseRansac::run(const Correspondence* correspondences, std::size_t count, ProjectFn project,
                             const void* ctx, const RansacOptions& options) {
  RansacResult result;
  project_ = project;
  ctx_ = ctx;
  count_ = 0;
  group_count_ = 0;
  result.status = prepare(correspondences, count, options);
  if (!result.status.ok()) return result;
  rng_state_ = options.seed;
  result.cost = kInfinity;
  int needed = options.max_iterations;
  std::array<Vector3d, 3> bearings, points;
  int it = 0;
  for (; it < needed; ++it) {
    if (!singleGroupSample(it)) {
      const int a = uniformBelow(unit_count_);
      int b = uniformBelow(unit_count_ - 1);
      if (b >= a) ++b;
      int c = uniformBelow(unit_count_ - 2);  // skip a and b in increasing order
      const int lo = std::min(a, b), hi = std::max(a, b);
      if (c >= lo) ++c;
      if (c >= hi) ++c;
      const int idx[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) bearings[k] = units_[idx[k]].bearing_C, points[k] = units_[idx[k]].point_T;
      tryHypotheses(bearings, points, &result, &needed, options);
    } else {
      // Three corners of one symmetric group, in each cyclic shift.
      const RansacGroup& grp = groups_[symmetric_groups_[uniformBelow(symmetric_group_count_)]];
      const int n = grp.count;
      const int a = uniformBelow(n);
      int b = uniformBelow(n - 1);
      if (b >= a) ++b;
      int c = uniformBelow(n - 2);
      const int lo = std::min(a, b), hi = std::max(a, b);
      if (c >= lo) ++c;
      if (c >= hi) ++c;
      const int idx[3] = {a, b, c};
      for (int s = 0; s < n; ++s) {
        for (int k = 0; k < 3; ++k) {
          bearings[k] = corr_[grp.first + idx[k]].bearing();
          points[k] = corr_[grp.first + (idx[k] + s) % n].point();
        }
        tryHypotheses(bearings, points, &result, &needed, options);
      }
    }
  }
  result.iterations = it;
  if (result.cost < kInfinity && options.polish_final) {
    int unused = needed;
    localOptimization(&result, &unused, options);  // settles a best found by a rough sample
  }
  if (!(result.cost < kInfinity)) {
    result.status = Status::failure(StatusCode::kNotFound, "RANSAC found no valid pose hypothesis");
    std::fill(best_mask_.get(), best_mask_.get() + count_, std::uint8_t{0});
    return result;
  }
  // The best's mask, shifts, cost and inliers were kept when it was scored.
  if (result.inliers < options.min_inliers)
    result.status = Status::failure(StatusCode::kNotFound, "RANSAC: too few inliers");
  return result;
}

}  // namespace fidpose
