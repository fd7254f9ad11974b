// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Cholesky>
#include <cstdint>
#include <memory>

#include "camera/camera_model.hpp"
#include "core/status.hpp"
#include "estimate/pose_refine.hpp"
#include "track/motion_model.hpp"

namespace fidpose {

/// Sizes and noise of a SlidingWindow.
struct WindowOptions {
  int capacity_frames = 8;          ///< K, states kept (>= 1)
  int max_blocks_per_frame = 64;    ///< observation blocks kept per frame
  double accel_psd = 1e-3;          ///< m^2/s^3, white linear acceleration
  double angular_accel_psd = 1e-3;  ///< rad^2/s^3, white angular acceleration
  double huber_sigmas = 3.0;        ///< Huber threshold per block, as RefineOptions::huber_sigmas
  double edge_shift_prior_px = kEdgeShiftPriorPx;  ///< a frame's edge shift prior, as RefineOptions
};

/// What the last solve found for the newest frame.
struct WindowSolution {
  int iterations = 0;
  int inlier_blocks = 0;  ///< newest frame's blocks with full weight
  int points = 0;         ///< their points
  double rms_px = 0.0;    ///< RMS pixel residual of those points
};

/// A fixed-lag smoother with the marker map fixed: up to K consecutive TrackStates, coupled by the
/// constant-velocity motion factors (covariance processCovariance(dt)), each with its frame's reprojection
/// factors (whitened observation blocks under a Huber loss; a frame of two quad blocks or more has its own
/// edge shift, as refinePose fits it, eliminated frame by frame), and a Gaussian prior on the oldest state.
/// When a frame is pushed onto a full window the oldest state is marginalised (Schur complement at the
/// current estimate) into the prior on the next one, so its information is kept. The normal matrix is block
/// tridiagonal (12x12 blocks); it is factored block by block, and the last Schur complement of the forward
/// elimination is the information matrix of the newest state's marginal. Everything is allocated by init().
class SlidingWindow {
 public:
  /// Allocates K states and their blocks; `camera` (borrowed, must outlive the window) is what the
  /// reprojection factors project through. kInvalidArgument for sizes or densities out of range.
  Status init(const WindowOptions& options, const CameraModel& camera);
  /// Forgets every state and the prior.
  void clear();
  /// States in the window.
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] int capacity() const { return options_.capacity_frames; }

  /// Empties the window and starts it with one state at `t_us`: `initial` as its estimate, a prior of mean
  /// `initial` and information `prior_information` (12x12, [dt dtheta dv dw]; zero rows leave a component to
  /// the frame's observations), and `count` blocks (whitened; more than max_blocks_per_frame are dropped,
  /// returned in *dropped when given).
  void start(std::int64_t t_us, const TrackState& initial, const Mat12& prior_information,
             const ObservationBlock* blocks, int count, int* dropped = nullptr);

  /// Appends a state at `t_us` (after the newest) with `initial` as its first estimate and its blocks
  /// (possibly none), marginalising the oldest state first when the window is full (K >= 2; with K = 1 the
  /// old state becomes the prior of the new one). kInvalidArgument when the window is empty or t_us does not
  /// follow the newest state; kDegenerate when the marginal is not positive definite (the window is then
  /// unchanged).
  Status push(std::int64_t t_us, const TrackState& initial, const ObservationBlock* blocks, int count,
              int* dropped = nullptr);

  /// Levenberg-Marquardt over every state of the window, at most `max_iterations` steps, then the newest
  /// state's marginal covariance. kDegenerate when the normal matrix is not positive definite.
  Status solve(int max_iterations, WindowSolution* solution);

  /// The newest state and its time.
  [[nodiscard]] const TrackState& newest() const;
  [[nodiscard]] std::int64_t newestTime() const;
  /// The newest state's 12x12 marginal covariance from the last solve ([dt dtheta dv dw], DESIGN.md's
  /// convention for the pose part, m/s and rad/s for the velocities).
  [[nodiscard]] const Mat12& newestCovariance() const { return newest_cov_; }

 private:
  // Frame i of the window (0 = oldest): its blocks live in ring slot (head_ + i) % K, so dropping the
  // oldest frame moves no block.
  [[nodiscard]] const ObservationBlock* blocksOf(int i) const;
  [[nodiscard]] ObservationBlock* mutableBlocksOf(int i) const;
  void storeBlocks(int i, const ObservationBlock* blocks, int count, int* dropped);
  [[nodiscard]] double dtAfter(int i) const;
  // A frame's edge shift (RefineOptions::fit_edge_shift), eliminated from its normal equations: its
  // coupling to the pose (h), its information (hbb) and right-hand side (gb), for the back substitution.
  struct FrameShift {
    Eigen::Matrix<double, 6, 1> h = Eigen::Matrix<double, 6, 1>::Zero();
    double hbb = 0.0;
    double gb = 0.0;
    bool fitted = false;
  };
  // Normal equations of the window at `states` and their frames' edge shifts `shifts` into D_, B_, g_
  // (and frame_shift_) and the cost; statistics of the newest frame into `stats` when given. False when a
  // point is behind the camera. Only the cost when `with_system` is false.
  bool buildSystem(const TrackState* states, const double* shifts, bool with_system, double* cost,
                   WindowSolution* stats);
  // Frame i's reprojection factors at `state` and edge shift `shift` added to D and g (pose rows; skipped
  // when null) and the cost. A frame of two quad blocks or more fits an edge shift as refinePose does: it
  // is eliminated from D and g (their pose rows then hold its marginal), and what the back substitution
  // needs goes to `eliminated` (with D only).
  bool addFrame(int i, const TrackState& state, double shift, Mat12* D, Vec12* g, double* cost,
                WindowSolution* stats, FrameShift* eliminated) const;
  // Block-tridiagonal forward elimination and back substitution of the system with its diagonal scaled by
  // 1 + lambda, into delta_; false when not positive definite.
  bool solveSystem(double lambda);

  WindowOptions options_;
  const CameraModel* camera_ = nullptr;
  int size_ = 0;
  int head_ = 0;
  std::unique_ptr<TrackState[]> states_;  ///< by window position, oldest first
  std::unique_ptr<std::int64_t[]> t_us_;
  std::unique_ptr<int[]> block_counts_;
  std::unique_ptr<ObservationBlock[]> blocks_;  ///< K slots of max_blocks_per_frame
  TrackState prior_mean_;
  Mat12 prior_information_ = Mat12::Zero();
  // Scratch of the solve, K each.
  std::unique_ptr<Mat12[]> D_;
  std::unique_ptr<Mat12[]> B_;  ///< B_[i]: coupling of states i and i + 1
  std::unique_ptr<Vec12[]> g_;
  std::unique_ptr<Vec12[]> y_;
  std::unique_ptr<Eigen::LLT<Mat12>[]> llt_;
  std::unique_ptr<Vec12[]> delta_;
  std::unique_ptr<TrackState[]> trial_;
  std::unique_ptr<double[]> shift_;  ///< by window position: each frame's edge shift, px
  std::unique_ptr<double[]> trial_shift_;
  std::unique_ptr<FrameShift[]> frame_shift_;  ///< by window position, from the last buildSystem
  Mat12 newest_cov_ = Mat12::Zero();
};

}  // namespace fidpose
