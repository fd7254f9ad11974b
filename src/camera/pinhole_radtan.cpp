// SPDX-License-Identifier: Apache-2.0
#include "camera/pinhole_radtan.hpp"

#include <cmath>

#include "camera/radtan_distortion.hpp"

namespace fidpose {

PinholeRadtan PinholeRadtan::ideal(int width, int height, double f) {
  PinholeRadtan cam;
  cam.width = width;
  cam.height = height;
  cam.fx = f;
  cam.fy = f;
  cam.cx = 0.5 * (width - 1);
  cam.cy = 0.5 * (height - 1);
  return cam;
}

bool PinholeRadtan::hasDistortion() const {
  for (double c : dist) {
    if (c != 0.0) return true;
  }
  return false;
}

Eigen::Vector2d PinholeRadtan::distortNormalized(const Eigen::Vector2d& xy) const {
  return radtanDistort(dist, xy);
}

bool PinholeRadtan::project(const Eigen::Vector3d& p_cam, Point2* px) const {
  if (!(p_cam.z() > 0.0)) return false;
  const double inv_z = 1.0 / p_cam.z();
  const Eigen::Vector2d d = radtanDistort(dist, Eigen::Vector2d(p_cam.x() * inv_z, p_cam.y() * inv_z));
  px->x = fx * d.x() + cx;
  px->y = fy * d.y() + cy;
  return true;
}

bool PinholeRadtan::undistortNormalized(const Eigen::Vector2d& xy_distorted, Eigen::Vector2d* xy) const {
  if (!hasDistortion()) {
    *xy = xy_distorted;
    return true;
  }
  return radtanUndistort(dist, xy_distorted, xy, kMaxUndistortIterations);
}

bool PinholeRadtan::unproject(Point2 px, Eigen::Vector3d* ray) const {
  const Eigen::Vector2d xd((px.x - cx) / fx, (px.y - cy) / fy);
  Eigen::Vector2d xy;
  const bool ok = undistortNormalized(xd, &xy);
  *ray = Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
  return ok && ray->allFinite();
}

CameraModel PinholeRadtan::toCameraModel() const {
  return CameraModel::radTan(width, height, fx, fy, cx, cy, dist);
}

bool PinholeRadtan::fromCameraModel(const CameraModel& model, PinholeRadtan* out) {
  if (model.lens() != LensModel::kRadTan) return false;
  const int n = model.coefficientCount();
  if (n != 0 && n != 4 && n != 5 && n != 8) return false;
  PinholeRadtan cam;
  cam.width = model.width();
  cam.height = model.height();
  cam.fx = model.fx();
  cam.fy = model.fy();
  cam.cx = model.cx();
  cam.cy = model.cy();
  const std::span<const double> k = model.coefficients();
  for (std::size_t i = 0; i < k.size(); ++i) cam.dist[i] = k[i];
  *out = cam;
  return true;
}

}  // namespace fidpose
