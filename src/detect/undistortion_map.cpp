// SPDX-License-Identifier: Apache-2.0
#include "detect/undistortion_map.hpp"

#include <cmath>
#include <limits>

namespace fidpose {

Status UndistortionMap::init(const CameraModel& camera) {
  reset();
  const Status s = camera.validate();
  if (!s.ok()) return s;
  camera_ = camera;
  const int w = camera.width(), h = camera.height();
  table_.allocate(2 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  table_.resizeUninitialized(table_.capacity());
  float* out = table_.data();
  const float undefined = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x, out += 2) {
      Eigen::Vector3d ray;
      if (!camera.unproject(Eigen::Vector2d(x, y), &ray) || !(ray.z() > 1e-6)) {
        out[0] = out[1] = undefined;
        continue;
      }
      out[0] = static_cast<float>(ray.x() / ray.z());
      out[1] = static_cast<float>(ray.y() / ray.z());
    }
  }
  width_ = w;
  height_ = h;
  return Status::success();
}

void UndistortionMap::reset() {
  table_.allocate(0);
  width_ = 0;
  height_ = 0;
}

bool UndistortionMap::undistort(Point2 px, Point2* xn) const {
  Eigen::Vector3d ray;
  if (!camera_.unproject(Eigen::Vector2d(px.x, px.y), &ray) || !(ray.z() > 1e-6)) return false;
  xn->x = ray.x() / ray.z();
  xn->y = ray.y() / ray.z();
  return true;
}

bool UndistortionMap::distort(Point2 xn, Point2* px, double J[2][2]) const {
  Eigen::Vector2d p;
  Eigen::Matrix<double, 2, 3> J_p;
  if (!camera_.project(Eigen::Vector3d(xn.x, xn.y, 1.0), &p, &J_p)) return false;
  // At Z = 1, d(pixel) / d(X, Y) is d(pixel) / d(X/Z, Y/Z).
  *px = {p.x(), p.y()};
  J[0][0] = J_p(0, 0);
  J[0][1] = J_p(0, 1);
  J[1][0] = J_p(1, 0);
  J[1][1] = J_p(1, 1);
  return std::isfinite(px->x) && std::isfinite(px->y);
}

}  // namespace fidpose
