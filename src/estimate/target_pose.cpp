// SPDX-License-Identifier: Apache-2.0
#include "estimate/target_pose.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fidpose {
namespace {

// A marker's 4 corners (8 coordinates) fit a pose when their whitened chi-square is below the 99.9 %
// quantile of chi-square(8).
constexpr double kMarkerChi2 = 26.12;

bool projectThrough(const void* ctx, const Eigen::Vector3d& p_C, Eigen::Vector2d* px) {
  return static_cast<const CameraModel*>(ctx)->project(p_C, px);
}

// The median of the chi-square distribution with k degrees of freedom (Wilson and Hilferty).
double chiSquareMedian(double k) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a;
  return k * c * c * c;
}

// The markers' median chi-square over its expectation (`scratch` holds `count` values). A marker's eight
// whitened residuals about `fitted` parameters (the pose's six, and the edge shift) fitted to `count`
// markers keep 8 - fitted / count degrees of freedom.
double varianceFactor(const double* chi2, int count, int fitted, double* scratch) {
  if (count < 2) return 1.0;
  std::copy(chi2, chi2 + count, scratch);
  std::nth_element(scratch, scratch + count / 2, scratch + count);
  double median = scratch[count / 2];
  if (count % 2 == 0) median = 0.5 * (median + *std::max_element(scratch, scratch + count / 2));
  return median / chiSquareMedian(8.0 - static_cast<double>(fitted) / count);
}

}  // namespace

Status TargetPoseEstimator::init(int max_markers, const RansacOptions& ransac, const RefineOptions& refine) {
  if (max_markers < 1 || max_markers > (1 << 16)) {
    return Status::failure(StatusCode::kInvalidArgument, "target pose: max_markers not in 1..65536");
  }
  const Status s = ransac_.init(static_cast<std::size_t>(4 * max_markers));
  if (!s.ok()) return s;
  max_markers_ = max_markers;
  ransac_options_ = ransac;
  // The refinement below polishes the pose on pixels and covariances: RANSAC needs only one round of local
  // optimisation per better hypothesis (to grow the consensus) and no final polish.
  ransac_options_.polish_final = false;
  ransac_options_.local_optimization_rounds = std::min(ransac_options_.local_optimization_rounds, 1);
  refine_options_ = refine;
  // No two refinements are compared here, so the refinement may end on the predicted decrease, saving the
  // evaluations that rounding would decide.
  refine_options_.stop_on_predicted_decrease = true;
  // Blur, sharpening and compression move every marker's sides alike; with two markers or more that
  // shift is fitted, so that the pose does not take it (docs/imaging_chains.md: the common edge shift).
  refine_options_.fit_edge_shift = true;
  correspondences_.allocate(static_cast<std::size_t>(4 * max_markers));
  blocks_.reset(new ObservationBlock[static_cast<std::size_t>(max_markers)]);
  active_.reset(new ObservationBlock[static_cast<std::size_t>(max_markers)]);
  selected_.reset(new std::uint8_t[static_cast<std::size_t>(max_markers)]);
  chi2_.reset(new double[static_cast<std::size_t>(max_markers)]);
  chi2_scratch_.reset(new double[static_cast<std::size_t>(max_markers)]);
  detection_of_group_.allocate(static_cast<std::size_t>(max_markers));
  marker_of_group_.allocate(static_cast<std::size_t>(max_markers));
  return Status::success();
}

Status TargetPoseEstimator::estimate(const CameraModel& camera, const MarkerMap& map,
                                     const MarkerDetection* detections, int count, TargetPose* pose) {
  if (max_markers_ == 0) return Status::failure(StatusCode::kInvalidArgument, "target pose: not initialised");
  *pose = TargetPose{};
  correspondences_.clear();
  detection_of_group_.clear();
  marker_of_group_.clear();
  for (int i = 0; i < count; ++i) {
    const MarkerDetection& d = detections[i];
    const int m = map.find(d.kind, d.dictionary, d.id);
    if (m < 0) continue;
    if (detection_of_group_.full()) break;  // more map markers seen than sized for: the rest are left out
    const std::array<Eigen::Vector3d, 4>& corners_T = map.cornersT(static_cast<std::size_t>(m));
    const int group = static_cast<int>(detection_of_group_.size());
    bool usable = true;
    for (int c = 0; c < 4 && usable; ++c) {
      Eigen::Vector3d ray;
      usable = camera.unproject({d.corners[c].x, d.corners[c].y}, &ray) && d.corner_sigma_px[c] > 0.0;
      Correspondence k;
      k.setBearing(ray);
      k.pixel = d.corners[c];
      k.sigma_px = d.corner_sigma_px[c];
      k.setPoint(corners_T[static_cast<std::size_t>(c)]);
      k.group = group;
      k.symmetric = d.kind == MarkerKind::kDots;
      if (usable) correspondences_.push(k);
    }
    if (!usable) {  // drop this marker's corners already added
      while (!correspondences_.empty() && correspondences_.back().group == group) correspondences_.popBack();
      continue;
    }
    detection_of_group_.push(i);
    marker_of_group_.push(m);
  }
  pose->markers_matched = static_cast<int>(detection_of_group_.size());
  if (correspondences_.size() < 4)
    return Status::failure(StatusCode::kNotFound, "target pose: too few map markers seen");

  const RansacResult rr = ransac_.run(correspondences_.data(), correspondences_.size(), &projectThrough,
                                      &camera, ransac_options_);
  pose->ransac_iterations = rr.iterations;
  if (!rr.status.ok()) return rr.status;

  // Every matched marker becomes an observation block, its corners in the vertex order the consensus
  // chose for rotation-symmetric ones. The refinement starts from the markers at least half of whose
  // corners agree with the consensus (a per-corner threshold drops a good corner now and then); then each
  // marker is judged as a whole against the refined pose (its corners' chi-square), markers are dropped
  // or taken back accordingly, and the pose is refined again until the set settles.
  const std::uint8_t* inlier = ransac_.inlierMask();
  const RansacGroup* groups = ransac_.groups();
  int all = 0;
  for (int g = 0; g < ransac_.groupCount(); ++g) {
    const RansacGroup& grp = groups[g];
    if (grp.count != 4) continue;
    int agreeing = 0;
    for (int k = 0; k < 4; ++k) agreeing += inlier[grp.first + k] != 0;
    const int group_id = correspondences_[static_cast<std::size_t>(grp.first)].group;
    const MarkerDetection& d = detections[detection_of_group_[static_cast<std::size_t>(group_id)]];
    ObservationBlock& blk = blocks_[static_cast<std::size_t>(all)];
    blk.count = 4;
    blk.quad = d.kind != MarkerKind::kDots;
    for (int k = 0; k < 4; ++k) {
      const Correspondence& pixel_side = correspondences_[static_cast<std::size_t>(grp.first + k)];
      const Correspondence& point_side =
          correspondences_[static_cast<std::size_t>(grp.first + (k + grp.shift) % 4)];
      blk.px[k] = {pixel_side.pixel.x, pixel_side.pixel.y};
      blk.p_T[k] = {point_side.point_T[0], point_side.point_T[1], point_side.point_T[2]};
    }
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 8; ++c) blk.cov_px2(r, c) = d.corners_cov_px2[r][c];
    }
    if (!blk.whiten()) continue;  // a covariance that is not positive: the marker is left out
    selected_[static_cast<std::size_t>(all)] = agreeing >= 2;
    ++all;
  }
  Pose T = makePose(rr.R_C_T, rr.t_C_T);
  int used = 0;
  for (int round = 0; round < 4; ++round) {
    used = static_cast<int>(std::count(selected_.get(), selected_.get() + all, std::uint8_t{1}));
    if (used < 1)
      return Status::failure(StatusCode::kNotFound, "target pose: no marker agrees with the consensus");
    // Usually every marker is in: then the blocks need no copying.
    const ObservationBlock* refined_blocks = blocks_.get();
    if (used < all) {
      for (int i = 0, j = 0; i < all; ++i) {
        if (selected_[static_cast<std::size_t>(i)])
          active_[static_cast<std::size_t>(j++)] = blocks_[static_cast<std::size_t>(i)];
      }
      refined_blocks = active_.get();
    }
    const Status s = refinePose(camera, refined_blocks, used, T, refine_options_, &pose->refined);
    if (!s.ok()) return s;
    T = pose->refined.T_C_T;
    bool changed = false;
    for (int i = 0; i < all; ++i) {
      double chi2 = 0.0, rms = 0.0;
      const bool evaluated = evaluatePose(camera, &blocks_[static_cast<std::size_t>(i)], 1, T, &chi2, &rms,
                                          pose->refined.edge_shift_px);
      chi2_[static_cast<std::size_t>(i)] = evaluated ? chi2 : std::numeric_limits<double>::infinity();
    }
    // After the first refinement: do the corners scatter about the pose as their covariances say? When
    // the chi-square test of the consensus markers fails at 95 %, the markers' median chi-square (robust to
    // the few that are wrong) over its expectation is the variance factor, and every block's covariance is
    // scaled by it before the markers are judged and the pose refined again.
    if (round == 0) {
      double total = 0.0;
      for (int i = 0; i < all; ++i)
        total += selected_[static_cast<std::size_t>(i)] ? chi2_[static_cast<std::size_t>(i)] : 0.0;
      const int fitted = pose->refined.edge_shift_sigma_px > 0.0 ? 7 : 6;
      const int dof = 8 * used - fitted;
      if (dof > 0 && total > chiSquare95(dof)) {
        const double factor = varianceFactor(chi2_.get(), all, fitted, chi2_scratch_.get());
        if (factor > 1.0) {
          pose->variance_factor = factor;
          for (int i = 0; i < all; ++i) {
            ObservationBlock& blk = blocks_[static_cast<std::size_t>(i)];
            blk.cov_px2 *= factor;
            blk.whitening_ready = false;
            (void)blk.whiten();  // a positive multiple of a positive covariance
            chi2_[static_cast<std::size_t>(i)] /= factor;
          }
          changed = true;
        }
      }
    }
    for (int i = 0; i < all; ++i) {
      const bool fits = chi2_[static_cast<std::size_t>(i)] <= kMarkerChi2;
      changed = changed || fits != static_cast<bool>(selected_[static_cast<std::size_t>(i)]);
      selected_[static_cast<std::size_t>(i)] = fits;
    }
    if (!changed) break;
  }
  pose->markers_used = used;
  pose->dof = 2 * pose->refined.points - (pose->refined.edge_shift_sigma_px > 0.0 ? 7 : 6);
  return Status::success();
}

double chiSquare95(int dof) {
  constexpr double kZ95 = 1.6448536269514722;  // one-sided 95 % quantile of the standard normal
  const double k = std::max(dof, 1);
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + kZ95 * std::sqrt(a);
  return k * c * c * c;
}

}  // namespace fidpose
