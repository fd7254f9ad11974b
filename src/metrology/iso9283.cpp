// SPDX-License-Identifier: Apache-2.0
#include "metrology/iso9283.hpp"

#include <cmath>

namespace fidpose {

namespace {

bool poseFinite(const Pose& T) { return T.matrix().allFinite(); }

// The sample standard deviation (n - 1) of `values` about their mean; values.size() >= 2.
double sampleStdDev(const std::vector<double>& values) {
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double dev_sq = 0.0;
  for (double v : values) dev_sq += (v - mean) * (v - mean);
  return std::sqrt(dev_sq / static_cast<double>(values.size() - 1));
}

}  // namespace

std::optional<Iso9283Pose> iso9283PoseCharacteristics(const Pose& commanded,
                                                      const std::vector<Pose>& attained) {
  if (attained.size() < 2 || !poseFinite(commanded)) return std::nullopt;
  for (const Pose& T : attained) {
    if (!poseFinite(T)) return std::nullopt;
  }
  Iso9283Pose out;
  out.count = attained.size();
  const double n = static_cast<double>(attained.size());

  for (const Pose& T : attained) out.barycentre_m += T.translation();
  out.barycentre_m /= n;
  out.ap_xyz_m = out.barycentre_m - commanded.translation();
  out.ap_p_m = out.ap_xyz_m.norm();

  std::vector<double> distances;
  distances.reserve(attained.size());
  for (const Pose& T : attained) distances.push_back((T.translation() - out.barycentre_m).norm());
  for (double l : distances) out.l_bar_m += l;
  out.l_bar_m /= n;
  out.s_l_m = sampleStdDev(distances);
  out.rp_l_m = out.l_bar_m + 3.0 * out.s_l_m;

  // Angles as wrapped differences from the commanded ones: the mean difference is AP, and since
  // a_j = a_c + d_j (mod 2 pi) the spread of the d_j is that of the attained angles.
  const Eigen::Vector3d commanded_abc = eulerZyxVector(commanded.linear());
  std::array<std::vector<double>, 3> deltas;
  for (const Pose& T : attained) {
    const Eigen::Vector3d abc = eulerZyxVector(T.linear());
    for (int k = 0; k < 3; ++k)
      deltas[static_cast<std::size_t>(k)].push_back(wrapAngle(abc[k] - commanded_abc[k]));
  }
  for (int k = 0; k < 3; ++k) {
    const std::vector<double>& d = deltas[static_cast<std::size_t>(k)];
    double sum = 0.0;
    for (double v : d) sum += v;
    out.ap_abc_rad[k] = sum / n;
    out.rp_abc_rad[k] = 3.0 * sampleStdDev(d);
  }
  return out;
}

std::optional<RunRepeatability> runToRunRepeatability(const std::vector<std::vector<Vector6d>>& mean_error) {
  if (mean_error.empty()) return std::nullopt;
  RunRepeatability out;
  out.range_by_pose.reserve(mean_error.size());
  for (std::size_t pose = 0; pose < mean_error.size(); ++pose) {
    const std::vector<Vector6d>& runs = mean_error[pose];
    if (runs.size() < 2) return std::nullopt;
    Vector6d lo = runs.front(), hi = runs.front();
    for (const Vector6d& e : runs) {
      if (!e.allFinite()) return std::nullopt;
      lo = lo.cwiseMin(e);
      hi = hi.cwiseMax(e);
    }
    const Vector6d range = hi - lo;
    for (int k = 0; k < 6; ++k) {
      if (pose == 0 || range[k] > out.worst[k]) {
        out.worst[k] = range[k];
        out.worst_pose[static_cast<std::size_t>(k)] = pose;
      }
    }
    out.range_by_pose.push_back(range);
  }
  return out;
}

}  // namespace fidpose
