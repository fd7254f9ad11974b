// SPDX-License-Identifier: Apache-2.0
#include "track/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/time_arith.hpp"
#include "geometry/pose_error.hpp"
#include "geometry/so3.hpp"
#include "track/tracker_impl.hpp"

namespace fidpose {
namespace {

// A marker's 8 corner coordinates fit a pose when their whitened chi-square is below the 99.9 % quantile of
// chi-square(8), the gate of the single-frame estimate.
constexpr double kMarkerChi2 = 26.12;
// The frame's own estimate disagrees with the prediction beyond the 99.9 % quantile of chi-square(6): the
// motion is not what the model said (a jump, a collision, a wrong start); the window restarts.
constexpr double kResetChi2 = 22.46;
// Velocity prior of a window that starts from one frame: wide enough to let two frames decide.
constexpr double kDiffuseSpeedSigma = 10.0;  // m/s
constexpr double kDiffuseRateSigma = 10.0;   // rad/s
constexpr int kMaxWindowFrames = 64;
constexpr int kMaxMarkers = 1 << 16;

bool finiteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

Mat12 diffuseVelocityInformation() {
  Mat12 I = Mat12::Zero();
  I.block<3, 3>(6, 6).diagonal().setConstant(1.0 / (kDiffuseSpeedSigma * kDiffuseSpeedSigma));
  I.block<3, 3>(9, 9).diagonal().setConstant(1.0 / (kDiffuseRateSigma * kDiffuseRateSigma));
  return I;
}

}  // namespace

Status TrackerImpl::init(const TrackerConfig& config, const CameraModel& camera, const MarkerMap& map) {
  initialised_ = false;
  if (config.window_frames < 1 || config.window_frames > kMaxWindowFrames)
    return Status::failure(StatusCode::kInvalidArgument, "tracker: window_frames not in 1..64");
  if (config.max_markers < 1 || config.max_markers > kMaxMarkers)
    return Status::failure(StatusCode::kInvalidArgument, "tracker: max_markers not in 1..65536");
  if (!(std::isfinite(config.accel_psd) && config.accel_psd > 0.0) ||
      !(std::isfinite(config.angular_accel_psd) && config.angular_accel_psd > 0.0))
    return Status::failure(StatusCode::kInvalidArgument,
                           "tracker: accel_psd and angular_accel_psd must be > 0");
  if (config.max_coast_frames < 0 || !finiteNonNegative(config.max_coast_s))
    return Status::failure(StatusCode::kInvalidArgument,
                           "tracker: max_coast_frames and max_coast_s must be >= 0");
  if (!finiteNonNegative(config.roi_margin_px))
    return Status::failure(StatusCode::kInvalidArgument, "tracker: roi_margin_px must be >= 0");
  if (config.max_iterations < 1)
    return Status::failure(StatusCode::kInvalidArgument, "tracker: max_iterations must be >= 1");
  if (const Status s = camera.validate(); !s.ok()) return s;
  if (const Status s = estimator_.init(config.max_markers); !s.ok()) return s;
  WindowOptions options;
  options.capacity_frames = config.window_frames;
  options.max_blocks_per_frame = config.max_markers;
  options.accel_psd = config.accel_psd;
  options.angular_accel_psd = config.angular_accel_psd;
  if (const Status s = window_.init(options, camera); !s.ok()) return s;
  frame_blocks_.reset(new ObservationBlock[static_cast<std::size_t>(config.max_markers)]);
  config_ = config;
  camera_ = &camera;
  map_ = &map;
  dropped_ = 0;
  initialised_ = true;
  reset();
  return Status::success();
}

void TrackerImpl::setMap(const MarkerMap& map) {
  map_ = &map;
  reset();
}

void TrackerImpl::reset() { lose(); }

void TrackerImpl::lose() {
  window_.clear();
  status_ = TrackStatus::kLost;
  coast_frames_ = 0;
}

bool TrackerImpl::predict(std::int64_t t_us, TrackState* x, Mat12* P) const {
  if (window_.size() == 0 || t_us < window_.newestTime()) return false;
  const double dt = secondsBetweenUs(t_us, window_.newestTime());
  const TrackState& newest = window_.newest();
  *x = predictState(newest, dt);
  const Mat12 F = predictionJacobian(newest, dt);
  *P = F * window_.newestCovariance() * F.transpose();
  if (dt > 0.0) *P += processCovariance(dt, config_.accel_psd, config_.angular_accel_psd);
  return true;
}

bool TrackerImpl::beyondCoast(std::int64_t t_us) const {
  return window_.size() > 0 && secondsBetweenUs(t_us, window_.newestTime()) > config_.max_coast_s;
}

int TrackerImpl::gatherBlocks(const MarkerDetection* detections, int count, const Pose& T_ref,
                              double variance_factor, double edge_shift_px) {
  int n = 0;
  for (int i = 0; i < count; ++i) {
    const MarkerDetection& d = detections[i];
    const int m = map_->find(d.kind, d.dictionary, d.id);
    if (m < 0) continue;
    if (n == config_.max_markers) {
      ++dropped_;
      continue;
    }
    ObservationBlock& blk = frame_blocks_[static_cast<std::size_t>(n)];
    blk.count = 4;
    blk.whitening_ready = false;
    blk.quad = d.kind != MarkerKind::kDots;
    const bool joint = d.corners_cov_px2[0][0] > 0.0;
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 8; ++c) {
        // Without the joint covariance, the per-corner sigmas on the diagonal.
        const double sigma = d.corner_sigma_px[r / 2];
        blk.cov_px2(r, c) =
            variance_factor * (joint ? d.corners_cov_px2[r][c] : (r == c ? sigma * sigma : 0.0));
      }
    }
    if (!blk.whiten()) continue;
    const std::array<Eigen::Vector3d, 4>& corners_T = map_->cornersT(static_cast<std::size_t>(m));
    // A dot marker's corners start anywhere: the order that fits the frame's estimate best.
    const int shifts = d.kind == MarkerKind::kDots ? 4 : 1;
    double best_chi2 = kMarkerChi2;
    int best_shift = -1;
    for (int s = 0; s < shifts; ++s) {
      for (int k = 0; k < 4; ++k) {
        blk.px[k] = {d.corners[k].x, d.corners[k].y};
        blk.p_T[k] = corners_T[static_cast<std::size_t>((k + s) % 4)];
      }
      double chi2 = 0.0, rms = 0.0;
      if (evaluatePose(*camera_, &blk, 1, T_ref, &chi2, &rms, edge_shift_px) && chi2 <= best_chi2) {
        best_chi2 = chi2;
        best_shift = s;
      }
    }
    if (best_shift < 0) continue;  // the frame's consensus rejects this marker
    for (int k = 0; k < 4; ++k) blk.p_T[k] = corners_T[static_cast<std::size_t>((k + best_shift) % 4)];
    ++n;
  }
  return n;
}

void TrackerImpl::restart(std::int64_t t_us, const TargetPose& single, int blocks, bool tracking) {
  TrackState initial;
  initial.T_C_T = single.refined.T_C_T;
  Mat12 information = diffuseVelocityInformation();
  if (config_.window_frames == 1 && tracking) {
    // Frame by frame: the velocity is the difference of the last two poses, for the prediction only (the
    // pose rests on this frame alone, as its prior has no pose rows).
    const double dt = secondsBetweenUs(t_us, window_.newestTime());
    const TrackState& previous = window_.newest();
    initial.v_C = (initial.T_C_T.translation() - previous.T_C_T.translation()) / dt;
    initial.w_C = logSO3(initial.T_C_T.linear() * previous.T_C_T.linear().transpose()) / dt;
    const Mat12& P = window_.newestCovariance();
    for (int group = 0; group < 2; ++group) {
      const int o = 3 * group;
      const Eigen::Matrix3d cov = (P.block<3, 3>(o, o) + single.refined.cov.block<3, 3>(o, o)) / (dt * dt);
      const Eigen::LLT<Eigen::Matrix3d> llt(cov);
      if (llt.info() == Eigen::Success)
        information.block<3, 3>(6 + o, 6 + o) = llt.solve(Eigen::Matrix3d::Identity());
    }
  }
  window_.start(t_us, initial, information, frame_blocks_.get(), blocks);
}

Status TrackerImpl::update(std::int64_t t_us, const MarkerDetection* detections, int count, bool full_frame,
                           TrackOutput* out) {
  if (!initialised_) return Status::failure(StatusCode::kInvalidArgument, "tracker: not initialised");
  if (out == nullptr || count < 0 || (count > 0 && detections == nullptr))
    return Status::failure(StatusCode::kInvalidArgument, "tracker: no output or a negative detection count");
  if (window_.size() > 0 && t_us <= window_.newestTime())
    return Status::failure(StatusCode::kRefused, "tracker: frame times must increase");
  *out = TrackOutput{};
  out->t_us = t_us;
  out->searched_full_frame = full_frame;
  TargetPose single;
  const bool single_ok = estimator_.estimate(*camera_, *map_, detections, count, &single).ok();
  // The frame's corner covariances as the frame's own fit found them (its a-posteriori variance factor).
  const int blocks = single_ok ? gatherBlocks(detections, count, single.refined.T_C_T, single.variance_factor,
                                              single.refined.edge_shift_px)
                               : 0;
  const bool tracking = status_ != TrackStatus::kLost && window_.size() > 0 && !beyondCoast(t_us);

  if (!tracking) {
    if (blocks == 0) {
      lose();
      return Status::success();
    }
    restart(t_us, single, blocks, false);
  } else {
    TrackState predicted;
    Mat12 P;
    predict(t_us, &predicted, &P);
    if (blocks > 0) {
      const Eigen::Matrix<double, 6, 1> e = poseError(single.refined.T_C_T, predicted.T_C_T);
      const Eigen::Matrix<double, 6, 6> S = P.topLeftCorner<6, 6>() + single.refined.cov;
      const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(S);
      const bool agrees = ldlt.info() == Eigen::Success && e.dot(ldlt.solve(e)) <= kResetChi2;
      if (!agrees || config_.window_frames == 1) {
        restart(t_us, single, blocks, agrees);
      } else if (!window_.push(t_us, predicted, frame_blocks_.get(), blocks).ok()) {
        restart(t_us, single, blocks, false);
      }
    } else {
      ++coast_frames_;
      const double coasted_s = secondsBetweenUs(t_us, last_marker_t_us_);
      if (coast_frames_ > config_.max_coast_frames || coasted_s > config_.max_coast_s ||
          !window_.push(t_us, predicted, nullptr, 0).ok()) {
        lose();
        return Status::success();
      }
    }
  }

  WindowSolution solution;
  if (!window_.solve(config_.max_iterations, &solution).ok()) {
    lose();
    return Status::success();
  }
  const TrackState& x = window_.newest();
  status_ = blocks > 0 ? TrackStatus::kOk : TrackStatus::kCoasting;
  if (blocks > 0) {
    last_marker_t_us_ = t_us;
    coast_frames_ = 0;
  }
  out->status = status_;
  out->T_C_T = x.T_C_T;
  out->cov = window_.newestCovariance().topLeftCorner<6, 6>();
  out->velocity_C << x.v_C, x.w_C;
  out->markers_used = solution.inlier_blocks;
  out->points_used = solution.points;
  out->reproj_rms_px = solution.rms_px;
  out->window_frames_used = window_.size();
  if (blocks > 0) out->variance_factor = single.variance_factor;
  if (status_ == TrackStatus::kOk) {
    out->single_frame = single;
    out->single_frame_valid = true;
  }
  return Status::success();
}

}  // namespace fidpose
