// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/pose_problems.hpp"

#include <random>

#include <Eigen/Geometry>

namespace fidpose::tools {

CameraModel poseBenchCamera() {
  const double distortion[5] = {-0.05, 0.01, 0.0, 0.0, 0.0};
  return CameraModel::radTan(1280, 960, 1000.0, 1000.0, 639.5, 479.5, distortion);
}

namespace {

/// A target pose looking at the camera: its z axis towards the camera (T's z points out of the board),
/// tilted by `tilt` about a random in-plane axis, turned by a random angle about its normal, its origin
/// at `distance` along a ray through a random point of the central part of the image.
Pose samplePose(const CameraModel& camera, double distance, double tilt, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double two_pi = 6.283185307179586;
  const Eigen::Vector3d tilt_axis(std::cos(two_pi * unit(rng)), std::sin(two_pi * unit(rng)), 0.0);
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(tilt, tilt_axis.normalized()) *
       Eigen::AngleAxisd(two_pi * unit(rng), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  const double u = camera.width() * (0.3 + 0.4 * unit(rng));
  const double v = camera.height() * (0.3 + 0.4 * unit(rng));
  const Eigen::Vector3d ray((u - camera.cx()) / camera.fx(), (v - camera.cy()) / camera.fy(), 1.0);
  return makePose(R, distance * ray.normalized());
}

}  // namespace

std::vector<PoseProblem> makePoseProblems(const CameraModel& camera, const MarkerMap& map,
                                          const PoseProblemSpec& spec, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<PoseProblem> problems;
  constexpr int kMaxAttempts = 1000;
  for (int attempt = 0; attempt < kMaxAttempts * count && static_cast<int>(problems.size()) < count;
       ++attempt) {
    const double distance = spec.distance_min_m + (spec.distance_max_m - spec.distance_min_m) * unit(rng);
    const double tilt = spec.max_tilt_rad * unit(rng);
    PoseProblem p;
    p.T_C_T = samplePose(camera, distance, tilt, rng);
    bool inside = true;
    for (std::size_t i = 0; i < map.size() && inside; ++i) {
      const MapMarker& m = map.marker(i);
      MarkerDetection d;
      d.kind = m.kind;
      d.dictionary = m.dictionary;
      d.id = m.id;
      const double sigma = spec.sigma_min_px + (spec.sigma_max_px - spec.sigma_min_px) * unit(rng);
      for (int c = 0; c < 4 && inside; ++c) {
        const Eigen::Vector3d& corner_T = map.cornersT(i)[static_cast<std::size_t>(c)];
        Eigen::Vector2d px;
        inside = camera.project(p.T_C_T * corner_T, &px) && px.x() >= 0.0 && px.y() >= 0.0 &&
                 px.x() <= camera.width() - 1.0 && px.y() <= camera.height() - 1.0;
        px += sigma * Eigen::Vector2d(gauss(rng), gauss(rng));
        d.corners[c] = {px.x(), px.y()};
        d.corner_sigma_px[c] = sigma;
        d.corner_cov_px2[c][0] = d.corner_cov_px2[c][2] = sigma * sigma;
        p.points_T.push_back(corner_T);
        p.pixels.push_back(px);
      }
      for (int a = 0; a < 8; ++a) d.corners_cov_px2[a][a] = sigma * sigma;
      d.margin = 1.0;
      p.detections.push_back(d);
    }
    if (inside) problems.push_back(std::move(p));
  }
  return problems;
}

}  // namespace fidpose::tools
