// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "core/status.hpp"
#include "pose/correspondence.hpp"

namespace fidpose {

/// Projects a point of the camera frame (metres) to pixels with the caller's camera model; false when
/// the point cannot be projected (behind the camera, outside the model's domain). `ctx` is the caller's.
using ProjectFn = bool (*)(const void* ctx, const Eigen::Vector3d& p_C, Eigen::Vector2d* px);

/// Parameters of one PoseRansac::run.
struct RansacOptions {
  int max_iterations = 1000;             ///< cap on minimal samples drawn (each: one P3P, <= 4 hypotheses)
  double inlier_threshold_sigmas = 3.0;  ///< inlier when |reprojection error| <= this * sigma_px
  double confidence = 0.999;             ///< adaptive stop: probability of having drawn one all-inlier sample
  int min_inliers = 4;                   ///< fewer inlier correspondences than this: no pose (kNotFound)
  std::uint64_t seed = 1;                ///< PRNG seed; the same seed and input give the same result
  /// Local optimisation of the final best hypothesis; a caller that refines the pose itself afterwards
  /// (estimate/target_pose) turns it off.
  bool polish_final = true;
  /// Rounds of local optimisation (re-scored Gauss-Newton on the inliers) each time a better hypothesis is
  /// found, at most; 0 turns it off. A caller that refines afterwards needs few.
  int local_optimization_rounds = 8;
};

/// The outcome of PoseRansac::run. The inlier mask and the chosen shifts stay in the PoseRansac object.
struct RansacResult {
  Status status;
  Eigen::Matrix3d R_C_T = Eigen::Matrix3d::Identity();  ///< best hypothesis: x_C = R_C_T X_T + t_C_T
  Eigen::Vector3d t_C_T = Eigen::Vector3d::Zero();      ///< metres
  int inliers = 0;                                      ///< correspondences within the threshold
  int iterations = 0;                                   ///< minimal samples drawn
  /// Truncated quadratic (MSAC) cost of the best hypothesis: sum over correspondences of
  /// min(e^2, threshold^2), e = reprojection error / sigma_px. Lower is better; hypotheses are ranked by it.
  double cost = 0.0;
};

/// One group of consecutive correspondences (one marker) after a run.
struct RansacGroup {
  std::int32_t group = 0;  ///< the `group` value of its correspondences
  int first = 0;           ///< index of its first correspondence
  int count = 0;           ///< number of correspondences
  bool symmetric = false;  ///< its order is known up to a cyclic shift
  int shift = 0;    ///< chosen shift s (image corner k <-> 3D point (k + s) mod count); 0 if not symmetric
  int inliers = 0;  ///< inlier correspondences of the group under the best pose and shift
};

/// P3P inside RANSAC over the 2D-3D correspondences of the detected map markers (DESIGN.md, pose stage),
/// with rotation-symmetric (dot) markers resolved by consensus.
///
/// Minimal samples are drawn from "units": every correspondence of a non-symmetric group, and for each
/// symmetric group of four corners its centre, which does not depend on the unknown shift: the ray
/// through the intersection of the image diagonals (corners 0-2 and 1-3, paired alike under every cyclic
/// shift) and the 3D intersection of the group's diagonals (a central projection keeps incidences, so
/// this holds with any lens distortion, the rays being undistorted). When symmetric groups exist, every
/// other sample (every sample when there are fewer than three units) is instead three corners of one
/// symmetric group tried in each cyclic shift: intact quads may be too few or collinear (a row of a board)
/// when many corners are outliers.
/// Each hypothesis is scored over all correspondences: non-symmetric ones directly, and each symmetric
/// group with the cyclic shift of lowest cost under that hypothesis, so that the other markers decide
/// the ordering. Hypotheses are ranked by the MSAC cost (Torr and Zisserman 2000). Each new best
/// hypothesis is locally optimised (LO-RANSAC, Chum, Matas, Kittler 2003): Gauss-Newton on the inliers'
/// bearing errors (tangent-plane residuals of the unit rays, weighted by 1/sigma^2; no camera model
/// needed), then re-scored with the shifts re-chosen, for a few rounds while the cost falls. The adaptive
/// stop uses the standard k = log(1 - confidence) / log(1 - P) with P = w^3 the probability of an
/// all-inlier sample, w the inlier fraction of units of the best hypothesis; with symmetric groups P is the
/// mean of w^3 and w_s^3 of the two alternating kinds of sample (w_s: inlier fraction of symmetric corners).
/// The result is the best (refined) hypothesis, not a final estimate: the pose stage's weighted
/// Levenberg-Marquardt in pixels follows.
///
/// Fixed memory: `init` allocates scratch for `max_correspondences`; `run` never allocates.
///
///     PoseRansac ransac;
///     ransac.init(256);
///     RansacResult r = ransac.run(corr.data(), corr.size(), &projectWithMyCamera, &camera, {});
///     if (r.status.ok()) { ... r.R_C_T, r.t_C_T, ransac.inlierMask()[i], ransac.groups()[g].shift ... }
class PoseRansac {
 public:
  PoseRansac() = default;
  PoseRansac(const PoseRansac&) = delete;
  PoseRansac& operator=(const PoseRansac&) = delete;

  /// Allocates scratch for up to `max_correspondences` correspondences. Init-time only.
  Status init(std::size_t max_correspondences);

  /// Runs RANSAC on `count` correspondences. Status kInvalidArgument (non-finite values, sigma <= 0, a
  /// null projection, bad options), kCapacityExceeded (more than `init` allowed), kDegenerate (fewer than
  /// three usable units), kNotFound (no hypothesis with `min_inliers`). Allocation-free.
  RansacResult run(const Correspondence* correspondences, std::size_t count, ProjectFn project,
                   const void* ctx, const RansacOptions& options);

  /// After run: 1 for the inliers of the best hypothesis, per correspondence (count entries).
  [[nodiscard]] const std::uint8_t* inlierMask() const { return best_mask_.get(); }
  /// After run: the groups in the order of the correspondences, with their chosen shifts.
  [[nodiscard]] const RansacGroup* groups() const { return groups_.get(); }
  [[nodiscard]] int groupCount() const { return group_count_; }
  /// After run: the index of the correspondence whose 3D point is paired with correspondence i's pixel
  /// under the chosen shift (i itself for non-symmetric groups).
  [[nodiscard]] int matchedPointIndex(int i) const;

 private:
  struct Unit {
    Eigen::Vector3d bearing_C;  // unit ray, camera frame
    Eigen::Vector3d point_T;    // target frame, metres
  };

  Status prepare(const Correspondence* correspondences, std::size_t count, const RansacOptions& options);
  struct Counts {
    int inliers = 0;            // correspondences
    int inlier_units = 0;       // ordered corners and intact symmetric quads
    int symmetric_inliers = 0;  // corners of symmetric groups
  };
  double score(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double stop_above, Counts* counts);
  void keepScored();
  int samplesNeeded(const Counts& counts, const RansacOptions& options) const;
  [[nodiscard]] bool singleGroupSample(int iteration) const;
  bool refinePose(Eigen::Matrix3d* R, Eigen::Vector3d* t) const;
  void localOptimization(RansacResult* best, int* needed, const RansacOptions& options);
  int matchedIndex(int group_index, int k) const;
  void tryHypotheses(const std::array<Eigen::Vector3d, 3>& bearings_C,
                     const std::array<Eigen::Vector3d, 3>& points_T, RansacResult* best, int* needed,
                     const RansacOptions& options);
  std::uint64_t nextRandom();
  int uniformBelow(int n);

  std::size_t capacity_ = 0;
  const Correspondence* corr_ = nullptr;
  int count_ = 0;
  ProjectFn project_ = nullptr;
  const void* ctx_ = nullptr;
  double threshold_sq_ = 9.0;
  std::uint64_t rng_state_ = 0;  // SplitMix64 state (core/random.hpp), set to the seed by run

  std::unique_ptr<Unit[]> units_;  // sampling units (capacity_)
  int unit_count_ = 0;
  std::unique_ptr<RansacGroup[]> groups_;  // consecutive runs of equal group (capacity_)
  int group_count_ = 0;
  std::unique_ptr<int[]> symmetric_groups_;  // indices into groups_ of symmetric groups with >= 3 members
  int symmetric_group_count_ = 0;
  int symmetric_corner_count_ = 0;             // corners in those groups
  std::unique_ptr<Eigen::Vector2d[]> px_;      // projections of a symmetric group's 3D points
  std::unique_ptr<std::uint8_t[]> px_ok_;      // whether they projected
  std::unique_ptr<std::uint8_t[]> best_mask_;  // inliers of the best hypothesis
  // Inlier mask, shift and inliers per group of the hypothesis last scored; keepScored() makes them the
  // best's, so that the best never needs scoring again.
  std::unique_ptr<std::uint8_t[]> scored_mask_;
  std::unique_ptr<int[]> scored_shift_;
  std::unique_ptr<int[]> scored_group_inliers_;
  std::unique_ptr<Eigen::Matrix<double, 2, 3>[]> tangent_;  // tangent-plane basis at each bearing
};

}  // namespace fidpose
