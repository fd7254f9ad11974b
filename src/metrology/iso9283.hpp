// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose.hpp"
#include "metrology/pose_errors.hpp"

namespace fidpose {

/// ISO 9283 pose accuracy and repeatability of one commanded pose and its n attained poses, positions in
/// the parent frame of the poses (metres), angles Z-Y-X (radians): a = roll_x, b = pitch_y, c = yaw_z.
struct Iso9283Pose {
  std::size_t count = 0;  ///< n, the attained poses
  /// Barycentre of the attained positions (xbar, ybar, zbar), metres.
  Eigen::Vector3d barycentre_m = Eigen::Vector3d::Zero();
  /// AP_x, AP_y, AP_z = barycentre - commanded position, metres.
  Eigen::Vector3d ap_xyz_m = Eigen::Vector3d::Zero();
  /// AP_P = |barycentre - commanded position|, metres.
  double ap_p_m = 0.0;
  /// AP_a, AP_b, AP_c = mean attained angle - commanded angle [roll_x, pitch_y, yaw_z], radians. Each
  /// attained angle enters as its wrapped difference from the commanded one, so that a spread across
  /// +/-pi averages correctly.
  Eigen::Vector3d ap_abc_rad = Eigen::Vector3d::Zero();
  /// lbar, the mean distance l_j of the attained positions from their barycentre, metres.
  double l_bar_m = 0.0;
  /// S_l, the sample standard deviation (n - 1) of the l_j, metres.
  double s_l_m = 0.0;
  /// RP_l = lbar + 3 S_l, metres.
  double rp_l_m = 0.0;
  /// RP_a, RP_b, RP_c = 3 S_a, 3 S_b, 3 S_c (the half-width of the +/- band), radians; S the sample
  /// standard deviation (n - 1) of the attained angles.
  Eigen::Vector3d rp_abc_rad = Eigen::Vector3d::Zero();
};

/// ISO 9283 (section 7.2.1 accuracy, 7.2.2 repeatability) for the commanded pose `commanded` (ground
/// truth, T_a_b) and the attained poses `attained` (the estimates of that pose, T_a_b). Empty when fewer
/// than two poses are given or a pose is not finite.
std::optional<Iso9283Pose> iso9283PoseCharacteristics(const Pose& commanded,
                                                      const std::vector<Pose>& attained);

/// Run-to-run repeatability as the Stewart-platform paper's Table 3 measures it, per error axis
/// [x, y, z (metres); roll_x, pitch_y, yaw_z (radians)].
struct RunRepeatability {
  /// Per pose: max over runs - min over runs of the run's mean error, per axis.
  std::vector<Vector6d> range_by_pose;
  /// Per axis: the largest range over the poses.
  Vector6d worst = Vector6d::Zero();
  /// Per axis: the index (into the input) of the pose with that largest range (the first on ties).
  std::array<std::size_t, 6> worst_pose{};
};

/// `mean_error[pose][run]`: the mean error over that run's samples, per axis [x, y, z, roll_x, pitch_y,
/// yaw_z] (e.g. the means of comparePoses' position_error_m and euler_error_rad). Empty when there is no
/// pose, a pose has fewer than two runs, or a value is not finite.
std::optional<RunRepeatability> runToRunRepeatability(const std::vector<std::vector<Vector6d>>& mean_error);

}  // namespace fidpose
