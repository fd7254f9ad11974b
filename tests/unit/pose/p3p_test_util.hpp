// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

namespace fidpose::test {

/// A random noiseless P3P problem with its true pose (x_C = R_C_T X_T + t_C_T).
struct P3PProblem {
  std::array<Eigen::Vector3d, 3> bearings_C;
  std::array<Eigen::Vector3d, 3> points_T;
  Eigen::Matrix3d R_C_T;
  Eigen::Vector3d t_C_T;
};

/// Three points 0.5-10 m in front of the camera within a 60 degree half-angle cone (a wide-angle lens),
/// in a target frame with a uniformly random rotation and a translation of up to 2 m.
inline P3PProblem randomP3PProblem(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  P3PProblem pb;
  const Eigen::Quaterniond q(n01(rng), n01(rng), n01(rng), n01(rng));
  pb.R_C_T = q.normalized().toRotationMatrix();
  pb.t_C_T = Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
  for (int i = 0; i < 3; ++i) {
    const double depth = 0.5 + 9.5 * u01(rng);
    const double theta = std::acos(1.0 - (1.0 - std::cos(1.0471975511965976)) * u01(rng));
    const double phi = 6.283185307179586 * u01(rng);
    const Eigen::Vector3d y(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                            std::cos(theta));
    pb.bearings_C[i] = y;
    pb.points_T[i] = pb.R_C_T.transpose() * (depth * y - pb.t_C_T);
  }
  return pb;
}

}  // namespace fidpose::test
