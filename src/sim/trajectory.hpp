// SPDX-License-Identifier: Apache-2.0
#pragma once

// Trajectories of a target on a test bench: the poses T_B_T of the target in the bench frame B, sampled at
// the camera's frame times, with the motion at each sample (for motion blur and the influencing
// parameters that depend on velocity). Built once per scene, on the host; they allocate.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/status.hpp"
#include "geometry/pose.hpp"

namespace fidpose {

/// One frame of a trajectory.
struct TrajectorySample {
  std::int64_t utime = 0;  ///< microseconds from the start of the trajectory
  Pose T_B_T = Pose::Identity();
  /// Velocity of the target's origin in B (m/s) and its angular velocity in B (rad/s) at utime.
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  /// The point of B about which the target turns at utime (on the rotation axis), metres. A point p of the
  /// target moves at v_B + w_B x (p - origin); split about this centre, w_B x (p - centre) is its tangential
  /// velocity and v_B - w_B x (origin - centre) the translation common to all points (the slide's motion).
  /// The target's origin when the motion has no rotation axis of its own.
  Eigen::Vector3d rotation_centre_B = Eigen::Vector3d::Zero();
  int pose_index = -1;  ///< nominal pose of a table (0-based), -1 on a continuous motion
  int run = 0;          ///< repetition of the whole trajectory, 0-based
};

/// The spacecraft paper's bench: a rotation stage carried by a linear slide. The target starts at
/// T_B_T0; the stage turns it about `axis_B` through `pivot_B` at `rate_rad_s` while the slide moves stage
/// and target along `slide_B` at `speed_m_s`:
///   R(t) = exp(rate t axis) R0,   p(t) = pivot + speed t slide + exp(rate t axis) (p0 - pivot).
struct RotationSlideParams {
  Pose T_B_T0 = Pose::Identity();
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();  ///< rotation axis (normalised here), B
  Eigen::Vector3d pivot_B = Eigen::Vector3d::Zero();  ///< a point of the axis at t = 0, metres
  double rate_rad_s = 0.0;
  Eigen::Vector3d slide_B = Eigen::Vector3d::UnitX();  ///< slide direction (normalised here), B
  double speed_m_s = 0.0;
  double frame_rate_hz = 30.0;
  int frames = 0;
};

/// Samples a rotation with a slide at frame_rate_hz, `frames` frames from t = 0. kInvalidArgument
/// (output untouched) for a non-positive frame rate, a negative frame count, a zero axis or slide
/// direction, or non-finite values.
Status rotationWithSlide(const RotationSlideParams& params, std::vector<TrajectorySample>* out);

/// A pose given as the Stewart-platform paper's Table 2 gives it: position in millimetres, angles in
/// degrees, R = Rz(gamma) Ry(beta) Rx(alpha). Returned in metres and radians.
Pose poseFromXyzMmAlphaBetaGammaDeg(double x_mm, double y_mm, double z_mm, double alpha_deg, double beta_deg,
                                    double gamma_deg);

/// The 13 evaluation poses of the platform centre with respect to the base, T_B_P, of the
/// Stewart-platform paper's Table 2, in its order.
std::vector<Pose> stewartPaperPoses();

/// The five ISO 9283 test poses in the measuring plane of a box (a cube in the standard) centred at
/// `centre_B` with edges `size` (metres, along the box's axes, which are B's axes rotated by R_B_box), all
/// with the orientation R_B_T. The measuring plane is the diagonal plane through the box's edges at
/// (x, z) = (-sx/2, +sz/2) and (+sx/2, -sz/2), in box axes. P1 is the centre; P2..P5 lie on the plane's
/// diagonals at a tenth of the diagonal's length from its corners, the corners taken in the order
/// (-x, +y, +z), (-x, -y, +z), (+x, +y, -z), (+x, -y, -z) of the box.
std::vector<Pose> iso9283Poses(const Eigen::Vector3d& centre_B, const Eigen::Vector3d& size,
                               const Eigen::Matrix3d& R_B_box, const Eigen::Matrix3d& R_B_T);

/// A table of poses visited in order, each held still for `frames_per_pose` frames at frame_rate_hz
/// (pose_index set, velocities zero). kInvalidArgument (output untouched) for an empty table, a
/// non-positive frame count or frame rate.
Status poseTableTrajectory(const std::vector<Pose>& poses, int frames_per_pose, double frame_rate_hz,
                           std::vector<TrajectorySample>* out);

/// The pose `dt_s` seconds after the sample's time, the motion held constant over dt (the turn about
/// rotation_centre_B at w_B and the common translation): exact for rotationWithSlide's motion, a
/// constant-velocity extrapolation otherwise. Sub-exposure poses for motion blur.
Pose poseAtOffset(const TrajectorySample& sample, double dt_s);

/// The trajectory `once` repeated `runs` times, run k starting `gap_s` seconds after run k-1 ended (its
/// last sample plus one frame period, `frame_rate_hz`), run indices set. kInvalidArgument (output untouched)
/// for fewer than one run, an empty trajectory, a negative gap or a non-positive frame rate.
Status repeatRuns(const std::vector<TrajectorySample>& once, int runs, double gap_s, double frame_rate_hz,
                  std::vector<TrajectorySample>* out);

}  // namespace fidpose
