// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "geometry/pose.hpp"

namespace fidpose {

/// 12-vectors and matrices of a tracker state's tangent space, order [dt dtheta dv dw] (see TrackState).
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

/// The tracker's state at one frame: the target's pose in the camera and its velocity, both in the camera
/// frame C. `v_C` (m/s) is the rate of T_C_T's translation, `w_C` (rad/s) the angular velocity with
/// dR_C_T/dt = [w_C]x R_C_T. Its perturbation is the left one of pose_refine, in C:
/// T (+) d = (exp(d_theta) R, t + d_t), v + d_v, w + d_w; its errors follow DESIGN.md's convention.
struct TrackState {
  Pose T_C_T = Pose::Identity();
  Eigen::Vector3d v_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_C = Eigen::Vector3d::Zero();
};

/// x (+) delta, delta in the order [dt dtheta dv dw].
TrackState applyStateUpdate(const TrackState& x, const Vec12& delta);

/// x (-) y = [t_x - t_y; log(R_x R_y^T); v_x - v_y; w_x - w_y], so x = y (+) (x (-) y) to first order.
Vec12 stateDifference(const TrackState& x, const TrackState& y);

/// The constant-velocity prediction `dt` seconds on: t + v dt, exp(w dt) R, same velocities.
TrackState predictState(const TrackState& x, double dt);

/// The Jacobian of predictState with respect to the left perturbation of x (a state error of x maps to
/// F times it at the prediction).
Mat12 predictionJacobian(const TrackState& x, double dt);

/// The covariance of the constant-velocity model's step over `dt` seconds for white accelerations of
/// spectral densities `accel_psd` (m^2/s^3) and `angular_accel_psd` (rad^2/s^3): per axis
/// q [[dt^3/3, dt^2/2], [dt^2/2, dt]] on (position or angle, velocity).
Mat12 processCovariance(double dt, double accel_psd, double angular_accel_psd);

/// The inverse of processCovariance, in closed form: per axis (1/q) [[12/dt^3, -6/dt^2], [-6/dt^2, 4/dt]].
Mat12 processInformation(double dt, double accel_psd, double angular_accel_psd);

/// The residual of the motion model between consecutive states a and b, `dt` seconds apart, with its
/// Jacobians with respect to the perturbations of a and b:
/// [t_b - t_a - v_a dt; log(R_b R_a^T) - w_a dt; v_b - v_a; w_b - w_a]. Its covariance is
/// processCovariance(dt).
Vec12 motionResidual(const TrackState& a, const TrackState& b, double dt, Mat12* J_a, Mat12* J_b);

}  // namespace fidpose
