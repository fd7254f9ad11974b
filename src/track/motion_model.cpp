// SPDX-License-Identifier: Apache-2.0
#include "track/motion_model.hpp"

#include "geometry/so3.hpp"

namespace fidpose {

TrackState applyStateUpdate(const TrackState& x, const Vec12& delta) {
  TrackState out;
  out.T_C_T.linear() = expSO3(delta.segment<3>(3)) * x.T_C_T.linear();
  out.T_C_T.translation() = x.T_C_T.translation() + delta.head<3>();
  out.v_C = x.v_C + delta.segment<3>(6);
  out.w_C = x.w_C + delta.tail<3>();
  return out;
}

Vec12 stateDifference(const TrackState& x, const TrackState& y) {
  Vec12 d;
  d.head<3>() = x.T_C_T.translation() - y.T_C_T.translation();
  d.segment<3>(3) = logSO3(x.T_C_T.linear() * y.T_C_T.linear().transpose());
  d.segment<3>(6) = x.v_C - y.v_C;
  d.tail<3>() = x.w_C - y.w_C;
  return d;
}

TrackState predictState(const TrackState& x, double dt) {
  TrackState out = x;
  out.T_C_T.translation() = x.T_C_T.translation() + dt * x.v_C;
  out.T_C_T.linear() = expSO3(dt * x.w_C) * x.T_C_T.linear();
  return out;
}

Mat12 predictionJacobian(const TrackState& x, double dt) {
  // exp(w dt) exp(d) R = exp(exp(w dt) d) exp(w dt) R, and exp((w + dw) dt) = exp(Jl(w dt) dw dt) exp(w dt).
  const Eigen::Vector3d phi = dt * x.w_C;
  Mat12 F = Mat12::Identity();
  F.block<3, 3>(0, 6) = dt * Eigen::Matrix3d::Identity();
  F.block<3, 3>(3, 3) = expSO3(phi);
  F.block<3, 3>(3, 9) = dt * leftJacobianSO3(phi);
  return F;
}

Mat12 processCovariance(double dt, double accel_psd, double angular_accel_psd) {
  Mat12 Q = Mat12::Zero();
  const double psd[2] = {accel_psd, angular_accel_psd};
  for (int group = 0; group < 2; ++group) {
    const double q = psd[group];
    for (int axis = 0; axis < 3; ++axis) {
      const int p = 3 * group + axis;  // position or angle
      const int v = 6 + p;             // its rate
      Q(p, p) = q * dt * dt * dt / 3.0;
      Q(p, v) = Q(v, p) = q * dt * dt / 2.0;
      Q(v, v) = q * dt;
    }
  }
  return Q;
}

Mat12 processInformation(double dt, double accel_psd, double angular_accel_psd) {
  Mat12 I = Mat12::Zero();
  const double psd[2] = {accel_psd, angular_accel_psd};
  for (int group = 0; group < 2; ++group) {
    const double q = psd[group];
    for (int axis = 0; axis < 3; ++axis) {
      const int p = 3 * group + axis;
      const int v = 6 + p;
      I(p, p) = 12.0 / (q * dt * dt * dt);
      I(p, v) = I(v, p) = -6.0 / (q * dt * dt);
      I(v, v) = 4.0 / (q * dt);
    }
  }
  return I;
}

Vec12 motionResidual(const TrackState& a, const TrackState& b, double dt, Mat12* J_a, Mat12* J_b) {
  const Eigen::Vector3d phi = logSO3(b.T_C_T.linear() * a.T_C_T.linear().transpose());
  Vec12 e;
  e.head<3>() = b.T_C_T.translation() - a.T_C_T.translation() - dt * a.v_C;
  e.segment<3>(3) = phi - dt * a.w_C;
  e.segment<3>(6) = b.v_C - a.v_C;
  e.tail<3>() = b.w_C - a.w_C;
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  if (J_a != nullptr) {
    // log(exp(d_b) R_b R_a^T exp(-d_a)): d/d d_b = Jl^-1(phi), d/d d_a = -Jr^-1(phi).
    J_a->setZero();
    J_a->block<3, 3>(0, 0) = -I3;
    J_a->block<3, 3>(0, 6) = -dt * I3;
    J_a->block<3, 3>(3, 3) = -rightJacobianInverseSO3(phi);
    J_a->block<3, 3>(3, 9) = -dt * I3;
    J_a->block<3, 3>(6, 6) = -I3;
    J_a->block<3, 3>(9, 9) = -I3;
  }
  if (J_b != nullptr) {
    *J_b = Mat12::Identity();
    J_b->block<3, 3>(3, 3) = leftJacobianInverseSO3(phi);
  }
  return e;
}

}  // namespace fidpose
