// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "core/status.hpp"

namespace fidpose {

/// The lens distortion family of a CameraModel.
enum class LensModel : std::uint8_t {
  kRadTan,   ///< OpenCV's pinhole radial-tangential: k1 k2 p1 p2 [k3 [k4 k5 k6]] (0, 4, 5 or 8 coefficients)
  kFisheye,  ///< Kannala–Brandt as OpenCV's cv::fisheye: k1 k2 k3 k4 (exactly 4 coefficients)
};

/// A calibrated camera: image size, pinhole intrinsics and one of OpenCV's distortion models.
///
/// Points are in the camera frame C (x right, y down, z forward along the optical axis; any length unit).
/// Pixels follow OpenCV's convention: the centre of pixel (0,0) is at (0,0). With (a, b) = (X/Z, Y/Z),
/// the distortion (radtan_distortion.hpp or fisheye_distortion.hpp) gives (x', y') and
///
///     u = fx x' + cx,   v = fy y' + cy
///
/// exactly as cv::projectPoints and cv::fisheye::projectPoints (no skew). Fixed-size plain data; no
/// method allocates or throws. Construction does not check the values: call validate().
///
///     const double d[5] = {0.0995, -0.206, 0.0075, 0.0034, 0.0};
///     const CameraModel cam = CameraModel::radTan(640, 480, 628.2, 628.2, 324.1, 260.9, d);
///     if (!cam.validate().ok()) ...
///     Eigen::Vector2d px;
///     Eigen::Matrix<double, 2, 3> J;
///     if (cam.project({0.1, 0.0, 1.0}, &px, &J)) ...
class CameraModel {
 public:
  static constexpr int kMaxCoefficients = 8;          ///< storage for distortion coefficients
  static constexpr int kMaxUnprojectIterations = 50;  ///< Newton iteration cap of unproject
  static constexpr int kMaxImageSide = 1 << 16;       ///< largest accepted width or height, pixels

  /// An empty model (zero size and focal lengths): validate() fails until it is filled.
  CameraModel() = default;

  /// A pinhole radial-tangential camera. `coefficients` in OpenCV's order k1 k2 p1 p2 [k3 [k4 k5 k6]];
  /// empty means no distortion. Sizes in pixels, focal lengths and principal point in pixels.
  static CameraModel radTan(int width, int height, double fx, double fy, double cx, double cy,
                            std::span<const double> coefficients = {});

  /// A fisheye (Kannala–Brandt) camera, `coefficients` = k1 k2 k3 k4 as cv::fisheye's D.
  static CameraModel fisheye(int width, int height, double fx, double fy, double cx, double cy,
                             std::span<const double> coefficients);

  /// Checks the values: image size present and positive (at most kMaxImageSide), focal lengths positive and
  /// finite, principal point finite, a coefficient count the model accepts, every coefficient finite. The
  /// failure's detail names the field ("fx", "image width", "distortion coefficient p1", ...).
  [[nodiscard]] Status validate() const;

  /// Projects the camera-frame point `p_C` to pixels and, when `J_p` is set, gives d(u, v) / d(X, Y, Z)
  /// (pixels per unit length) analytically. False, with outputs untouched, when the point is not in front
  /// of the camera (Z <= 0 or not finite). Points outside the image are projected too.
  bool project(const Eigen::Vector3d& p_C, Eigen::Vector2d* px,
               Eigen::Matrix<double, 2, 3>* J_p = nullptr) const;

  /// The unit ray of the camera frame (Z > 0) seen at pixel `px`: iterative undistortion with at most
  /// kMaxUnprojectIterations steps. False when it did not converge to 1e-12 (normalised units), when the
  /// solution lies where the distortion folds back (not one-to-one) or, for the fisheye, not in front of the
  /// camera; `ray` then holds the last estimate.
  bool unproject(const Eigen::Vector2d& px, Eigen::Vector3d* ray) const;

  /// Distortion of normalised coordinates (X/Z, Y/Z) to (x', y') and, when `J` is set, d(x', y') / d(X/Z,
  /// Y/Z).
  [[nodiscard]] Eigen::Vector2d distortNormalized(const Eigen::Vector2d& xy,
                                                  Eigen::Matrix2d* J = nullptr) const;

  /// Image width, pixels (0 = not known).
  [[nodiscard]] int width() const { return width_; }
  /// Image height, pixels (0 = not known).
  [[nodiscard]] int height() const { return height_; }
  /// Focal length along x, pixels.
  [[nodiscard]] double fx() const { return fx_; }
  /// Focal length along y, pixels.
  [[nodiscard]] double fy() const { return fy_; }
  /// Principal point x, pixels (OpenCV convention).
  [[nodiscard]] double cx() const { return cx_; }
  /// Principal point y, pixels (OpenCV convention).
  [[nodiscard]] double cy() const { return cy_; }
  /// The distortion family.
  [[nodiscard]] LensModel lens() const { return lens_; }
  /// Number of distortion coefficients as given (validate() checks it against the family).
  [[nodiscard]] int coefficientCount() const { return coefficient_count_; }
  /// The distortion coefficients as given, in OpenCV's order (at most kMaxCoefficients).
  [[nodiscard]] std::span<const double> coefficients() const;
  /// True when some distortion coefficient is non-zero.
  [[nodiscard]] bool hasDistortion() const;

  /// Sets the image size (pixels), e.g. for a calibration file that does not carry it.
  void setImageSize(int width, int height) {
    width_ = width;
    height_ = height;
  }

 private:
  static CameraModel make(LensModel lens, int width, int height, double fx, double fy, double cx, double cy,
                          std::span<const double> coefficients);

  LensModel lens_ = LensModel::kRadTan;
  int width_ = 0;
  int height_ = 0;
  double fx_ = 0.0, fy_ = 0.0, cx_ = 0.0, cy_ = 0.0;
  int coefficient_count_ = 0;
  /// radtan: k1 k2 p1 p2 k3 k4 k5 k6 with missing ones zero; fisheye: k1..k4 then zeros.
  double k_[kMaxCoefficients] = {0, 0, 0, 0, 0, 0, 0, 0};
};

}  // namespace fidpose
