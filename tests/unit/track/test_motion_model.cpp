// SPDX-License-Identifier: Apache-2.0
// The constant-velocity model: its residual's and its prediction's Jacobians against numeric differences,
// and the process covariance against its closed-form inverse.
#include <catch2/catch.hpp>

#include "geometry/so3.hpp"
#include "track/motion_model.hpp"

using namespace fidpose;

namespace {

TrackState someState(double s) {
  TrackState x;
  x.T_C_T.linear() = expSO3(Eigen::Vector3d(0.3, -1.1 * s, 2.0));
  x.T_C_T.translation() = Eigen::Vector3d(0.1, -0.2 * s, 0.9);
  x.v_C = Eigen::Vector3d(0.05, 0.02, -0.1 * s);
  x.w_C = Eigen::Vector3d(0.4 * s, -0.3, 0.2);
  return x;
}

Vec12 unit(int i, double h) {
  Vec12 d = Vec12::Zero();
  d[i] = h;
  return d;
}

}  // namespace

TEST_CASE("motion residual Jacobians match numeric differences", "[track]") {
  const TrackState a = someState(1.0);
  TrackState b = predictState(a, 0.05);
  b = applyStateUpdate(b, Vec12::Constant(0.01));
  const double dt = 0.05;
  Mat12 Ja, Jb;
  const Vec12 e0 = motionResidual(a, b, dt, &Ja, &Jb);
  const double h = 1e-6;
  Mat12 Na, Nb;
  for (int i = 0; i < 12; ++i) {
    Na.col(i) = (motionResidual(applyStateUpdate(a, unit(i, h)), b, dt, nullptr, nullptr) -
                 motionResidual(applyStateUpdate(a, unit(i, -h)), b, dt, nullptr, nullptr)) /
                (2 * h);
    Nb.col(i) = (motionResidual(a, applyStateUpdate(b, unit(i, h)), dt, nullptr, nullptr) -
                 motionResidual(a, applyStateUpdate(b, unit(i, -h)), dt, nullptr, nullptr)) /
                (2 * h);
  }
  CAPTURE(e0.transpose());
  CHECK((Ja - Na).cwiseAbs().maxCoeff() < 1e-6);
  CHECK((Jb - Nb).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("prediction Jacobian matches numeric differences", "[track]") {
  const TrackState x = someState(0.7);
  const double dt = 0.1;
  const Mat12 F = predictionJacobian(x, dt);
  const TrackState p0 = predictState(x, dt);
  const double h = 1e-6;
  Mat12 N;
  for (int i = 0; i < 12; ++i) {
    N.col(i) = (stateDifference(predictState(applyStateUpdate(x, unit(i, h)), dt), p0) -
                stateDifference(predictState(applyStateUpdate(x, unit(i, -h)), dt), p0)) /
               (2 * h);
  }
  CHECK((F - N).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("process information is the inverse of the process covariance", "[track]") {
  for (double dt : {1e-3, 1.0 / 30.0, 0.5}) {
    const Mat12 Q = processCovariance(dt, 2e-3, 5e-4);
    const Mat12 I = processInformation(dt, 2e-3, 5e-4);
    CHECK((Q * I - Mat12::Identity()).cwiseAbs().maxCoeff() < 1e-9);
  }
}
