// SPDX-License-Identifier: Apache-2.0
#include "camera/camera_model.hpp"

#include <algorithm>
#include <cmath>

#include "camera/fisheye_distortion.hpp"
#include "camera/radtan_distortion.hpp"

namespace fidpose {

namespace {

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

/// Static names for validate()'s messages, per family and coefficient index.
constexpr const char* kRadTanNotFinite[CameraModel::kMaxCoefficients] = {
    "distortion coefficient k1 is not finite", "distortion coefficient k2 is not finite",
    "distortion coefficient p1 is not finite", "distortion coefficient p2 is not finite",
    "distortion coefficient k3 is not finite", "distortion coefficient k4 is not finite",
    "distortion coefficient k5 is not finite", "distortion coefficient k6 is not finite"};
constexpr const char* kFisheyeNotFinite[4] = {
    "distortion coefficient k1 is not finite", "distortion coefficient k2 is not finite",
    "distortion coefficient k3 is not finite", "distortion coefficient k4 is not finite"};

}  // namespace

CameraModel CameraModel::make(LensModel lens, int width, int height, double fx, double fy, double cx,
                              double cy, std::span<const double> coefficients) {
  CameraModel m;
  m.lens_ = lens;
  m.width_ = width;
  m.height_ = height;
  m.fx_ = fx;
  m.fy_ = fy;
  m.cx_ = cx;
  m.cy_ = cy;
  m.coefficient_count_ = static_cast<int>(std::min<std::size_t>(coefficients.size(), 1u << 20));
  const std::size_t stored = std::min<std::size_t>(coefficients.size(), kMaxCoefficients);
  for (std::size_t i = 0; i < stored; ++i) m.k_[i] = coefficients[i];
  return m;
}

CameraModel CameraModel::radTan(int width, int height, double fx, double fy, double cx, double cy,
                                std::span<const double> coefficients) {
  return make(LensModel::kRadTan, width, height, fx, fy, cx, cy, coefficients);
}

CameraModel CameraModel::fisheye(int width, int height, double fx, double fy, double cx, double cy,
                                 std::span<const double> coefficients) {
  return make(LensModel::kFisheye, width, height, fx, fy, cx, cy, coefficients);
}

Status CameraModel::validate() const {
  if (width_ <= 0)
    return Status::failure(StatusCode::kInvalidArgument, "image width is missing or not positive");
  if (height_ <= 0) {
    return Status::failure(StatusCode::kInvalidArgument, "image height is missing or not positive");
  }
  if (width_ > kMaxImageSide)
    return Status::failure(StatusCode::kInvalidArgument, "image width is too large");
  if (height_ > kMaxImageSide)
    return Status::failure(StatusCode::kInvalidArgument, "image height is too large");
  if (!positiveFinite(fx_))
    return Status::failure(StatusCode::kInvalidArgument, "fx is not positive and finite");
  if (!positiveFinite(fy_))
    return Status::failure(StatusCode::kInvalidArgument, "fy is not positive and finite");
  if (!std::isfinite(cx_)) return Status::failure(StatusCode::kInvalidArgument, "cx is not finite");
  if (!std::isfinite(cy_)) return Status::failure(StatusCode::kInvalidArgument, "cy is not finite");
  if (lens_ == LensModel::kRadTan) {
    const int n = coefficient_count_;
    if (n != 0 && n != 4 && n != 5 && n != 8) {
      return Status::failure(StatusCode::kInvalidArgument,
                             "distortion coefficients: radial-tangential takes 0, 4, 5 or 8");
    }
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(k_[i])) return Status::failure(StatusCode::kInvalidArgument, kRadTanNotFinite[i]);
    }
  } else {
    if (coefficient_count_ != 4) {
      return Status::failure(StatusCode::kInvalidArgument,
                             "distortion coefficients: fisheye takes exactly 4");
    }
    for (int i = 0; i < 4; ++i) {
      if (!std::isfinite(k_[i])) return Status::failure(StatusCode::kInvalidArgument, kFisheyeNotFinite[i]);
    }
  }
  return Status::success();
}

std::span<const double> CameraModel::coefficients() const {
  return {k_, static_cast<std::size_t>(std::min(coefficient_count_, kMaxCoefficients))};
}

bool CameraModel::hasDistortion() const {
  return std::any_of(std::begin(k_), std::end(k_), [](double c) { return c != 0.0; });
}

Eigen::Vector2d CameraModel::distortNormalized(const Eigen::Vector2d& xy, Eigen::Matrix2d* J) const {
  if (lens_ == LensModel::kFisheye) {
    const double k[4] = {k_[0], k_[1], k_[2], k_[3]};
    return fisheyeDistort(k, xy, J);
  }
  return radtanDistort(k_, xy, J);
}

bool CameraModel::project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px,
                          Eigen::Matrix<double, 2, 3>* J_p) const {
  if (!(p_C.z() > 0.0) || !p_C.allFinite()) return false;
  const double inv_z = 1.0 / p_C.z();
  const Eigen::Vector2d ab(p_C.x() * inv_z, p_C.y() * inv_z);
  Eigen::Matrix2d J_d;
  const Eigen::Vector2d d = distortNormalized(ab, J_p != nullptr ? &J_d : nullptr);
  *px = Eigen::Vector2d(fx_ * d.x() + cx_, fy_ * d.y() + cy_);
  if (J_p != nullptr) {
    // d(a, b) / d(X, Y, Z) = [1/Z 0 -a/Z; 0 1/Z -b/Z].
    Eigen::Matrix<double, 2, 3> J_ab;
    J_ab << inv_z, 0.0, -ab.x() * inv_z, 0.0, inv_z, -ab.y() * inv_z;
    Eigen::Matrix2d J_uv = J_d;
    J_uv.row(0) *= fx_;
    J_uv.row(1) *= fy_;
    *J_p = J_uv * J_ab;
  }
  return true;
}

bool CameraModel::unproject(const Eigen::Vector2d& px, Eigen::Vector3d* ray) const {
  const Eigen::Vector2d xy_d((px.x() - cx_) / fx_, (px.y() - cy_) / fy_);
  if (lens_ == LensModel::kFisheye) {
    const double k[4] = {k_[0], k_[1], k_[2], k_[3]};
    return fisheyeUndistortToRay(k, xy_d, ray, kMaxUnprojectIterations);
  }
  Eigen::Vector2d xy = xy_d;
  const bool converged =
      !hasDistortion() ? xy_d.allFinite() : radtanUndistort(k_, xy_d, &xy, kMaxUnprojectIterations);
  *ray = Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
  return converged && ray->allFinite();
}

}  // namespace fidpose
