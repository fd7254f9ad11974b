// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

namespace fidpose {

/// The unit quaternion (w, x, y, z) of a rotation matrix, Hamilton convention (the quaternion rotates a
/// vector as R does). Shepperd's method: computed from the largest of w^2, x^2, y^2, z^2, so it is accurate
/// for every angle. The sign is chosen with w >= 0 (unique except at angle pi).
Eigen::Vector4d quaternionWxyzFromRotation(const Eigen::Matrix3d& R);

/// The rotation matrix of a quaternion (w, x, y, z); the quaternion is normalised first. A zero or
/// non-finite quaternion gives a matrix of NaN, so that bad input stays visible.
Eigen::Matrix3d rotationFromQuaternionWxyz(const Eigen::Vector4d& q_wxyz);

/// Z-Y-X (yaw-pitch-roll) Euler angles, radians: R = Rz(yaw) * Ry(pitch) * Rx(roll), rotations about the
/// axes of the parent frame applied x first. The angles reported for platform poses (DESIGN.md).
struct EulerZyx {
  double yaw_z = 0.0;    ///< about z, (-pi, pi]
  double pitch_y = 0.0;  ///< about y, [-pi/2, pi/2]
  double roll_x = 0.0;   ///< about x, (-pi, pi]
};

/// The rotation Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d rotationFromEulerZyx(const EulerZyx& angles);

/// The Z-Y-X angles of a rotation. At gimbal lock (|pitch| within ~1e-9 rad of pi/2) only yaw -/+ roll is
/// determined: roll is set to 0 and yaw carries the whole rotation about the vertical.
EulerZyx eulerZyxFromRotation(const Eigen::Matrix3d& R);

}  // namespace fidpose
