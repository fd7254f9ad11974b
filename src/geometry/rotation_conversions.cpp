// SPDX-License-Identifier: Apache-2.0
#include "geometry/rotation_conversions.hpp"

#include <cmath>

namespace fidpose {

Eigen::Vector4d quaternionWxyzFromRotation(const Eigen::Matrix3d& R) {
  const double trace = R(0, 0) + R(1, 1) + R(2, 2);
  Eigen::Vector4d q;
  // 4 w^2 = 1 + trace, 4 x^2 = 1 + R00 - R11 - R22, ...: divide by the largest of them.
  if (trace >= R(0, 0) && trace >= R(1, 1) && trace >= R(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + trace);  // 4 w
    q << 0.25 * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s;
  } else if (R(0, 0) >= R(1, 1) && R(0, 0) >= R(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2));  // 4 x
    q << (R(2, 1) - R(1, 2)) / s, 0.25 * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s;
  } else if (R(1, 1) >= R(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + R(1, 1) - R(0, 0) - R(2, 2));  // 4 y
    q << (R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, 0.25 * s, (R(1, 2) + R(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + R(2, 2) - R(0, 0) - R(1, 1));  // 4 z
    q << (R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, 0.25 * s;
  }
  if (q[0] < 0.0) q = -q;
  return q / q.norm();
}

Eigen::Matrix3d rotationFromQuaternionWxyz(const Eigen::Vector4d& q_wxyz) {
  const Eigen::Vector4d q = q_wxyz / q_wxyz.norm();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

Eigen::Matrix3d rotationFromEulerZyx(const EulerZyx& angles) {
  const double cz = std::cos(angles.yaw_z), sz = std::sin(angles.yaw_z);
  const double cy = std::cos(angles.pitch_y), sy = std::sin(angles.pitch_y);
  const double cx = std::cos(angles.roll_x), sx = std::sin(angles.roll_x);
  Eigen::Matrix3d R;
  R << cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx,  //
      sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx,   //
      -sy, cy * sx, cy * cx;
  return R;
}

EulerZyx eulerZyxFromRotation(const Eigen::Matrix3d& R) {
  EulerZyx a;
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  a.pitch_y = std::atan2(-R(2, 0), cos_pitch);
  if (cos_pitch > 1e-9) {
    a.yaw_z = std::atan2(R(1, 0), R(0, 0));
    a.roll_x = std::atan2(R(2, 1), R(2, 2));
  } else {
    // R01 = -sin(yaw -/+ roll), R11 = cos(yaw -/+ roll) at pitch = +/- pi/2; roll := 0.
    a.yaw_z = std::atan2(-R(0, 1), R(1, 1));
    a.roll_x = 0.0;
  }
  return a;
}

}  // namespace fidpose
