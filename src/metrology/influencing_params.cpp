// SPDX-License-Identifier: Apache-2.0
#include "metrology/influencing_params.hpp"

#include <algorithm>
#include <cmath>

namespace fidpose {

namespace {

// The angle in [0, pi/2] between the lines along two non-zero vectors.
double lineAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 of |a x b| and |a . b| keeps precision near 0 and pi/2, where acos of the cosine does not.
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));
}

// Mean over the points of the angle between a velocity and the projection line, skipping velocities that
// are zero next to the largest one. Empty when every velocity is zero.
template <typename VelocityOf>
std::optional<double> meanVelocityAngle(const std::vector<InfluencePoint>& points, VelocityOf velocity_of) {
  double largest = 0.0;
  for (const InfluencePoint& p : points) largest = std::max(largest, velocity_of(p).norm());
  if (!(largest > 0.0)) return std::nullopt;
  double sum = 0.0;
  int used = 0;
  for (const InfluencePoint& p : points) {
    const Eigen::Vector3d v = velocity_of(p);
    if (v.norm() <= 1e-12 * largest) continue;
    sum += lineAngle(v, p.p_C);
    ++used;
  }
  return sum / static_cast<double>(used);
}

}  // namespace

std::optional<InfluencingParams> influencingParameters(const std::vector<InfluencePoint>& points) {
  if (points.empty()) return std::nullopt;
  for (const InfluencePoint& p : points) {
    if (!p.p_C.allFinite() || !p.n_C.allFinite() || !p.v_rotation_C.allFinite() ||
        !p.v_translation_C.allFinite()) {
      return std::nullopt;
    }
    if (p.n_C.norm() == 0.0 || p.p_C.norm() == 0.0) return std::nullopt;
  }
  InfluencingParams out;
  out.n_points = static_cast<int>(points.size());
  const double n = static_cast<double>(points.size());

  Eigen::Vector3d barycentre = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = points.front().p_C, hi = points.front().p_C;
  for (const InfluencePoint& p : points) {
    out.beta_rad += lineAngle(Eigen::Vector3d::UnitZ(), p.n_C);
    out.alpha_rad += lineAngle(p.p_C, p.n_C);
    barycentre += p.p_C;
    lo = lo.cwiseMin(p.p_C);
    hi = hi.cwiseMax(p.p_C);
  }
  out.beta_rad /= n;
  out.alpha_rad /= n;
  barycentre /= n;
  out.long_z_m = hi.z() - lo.z();
  out.transv_x_m = hi.x() - lo.x();
  for (const InfluencePoint& p : points) out.dist_bar_m += (p.p_C - barycentre).norm();
  out.dist_bar_m /= n;
  out.dist_bc_m = barycentre.norm();

  out.alpha2_rad = meanVelocityAngle(points, [](const InfluencePoint& p) { return p.v_rotation_C; });
  out.alpha3_rad = meanVelocityAngle(points, [](const InfluencePoint& p) { return p.v_translation_C; });
  return out;
}

Eigen::Vector3d tangentialVelocity(const Eigen::Vector3d& omega_C, const Eigen::Vector3d& centre_C,
                                   const Eigen::Vector3d& p_C) {
  return omega_C.cross(p_C - centre_C);
}

void appendMarkerCorners(const Pose& T_C_M, double side_m, std::vector<InfluencePoint>* points) {
  const double h = 0.5 * side_m;
  const Eigen::Vector3d corners_M[4] = {{-h, h, 0.0}, {h, h, 0.0}, {h, -h, 0.0}, {-h, -h, 0.0}};
  const Eigen::Vector3d normal_C = T_C_M.linear().col(2);
  for (const Eigen::Vector3d& c : corners_M) {
    InfluencePoint p;
    p.p_C = T_C_M * c;
    p.n_C = normal_C;
    points->push_back(p);
  }
}

}  // namespace fidpose
