// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "pose/correspondence.hpp"

namespace fidpose::test {

/// An ideal pinhole camera for the RANSAC tests (the project's camera models are tested on their own).
struct TestPinhole {
  double fx = 800.0, fy = 800.0, cx = 639.5, cy = 479.5;
  int width = 1280, height = 960;
};

/// ProjectFn for TestPinhole.
inline bool projectTestPinhole(const void* ctx, const Eigen::Vector3d& p_C, Eigen::Vector2d* px) {
  const auto* cam = static_cast<const TestPinhole*>(ctx);
  if (!(p_C.z() > 1e-9)) return false;
  *px = {cam->fx * p_C.x() / p_C.z() + cam->cx, cam->fy * p_C.y() / p_C.z() + cam->cy};
  return true;
}

/// A board of markers and a camera looking at it, with the corners' correspondences.
struct RansacScene {
  TestPinhole camera;
  Eigen::Matrix3d R_C_T;
  Eigen::Vector3d t_C_T;
  std::vector<Correspondence> correspondences;
  std::vector<int> true_shift;  // per group (marker)
  std::vector<bool> outlier;    // per correspondence: pixel or 3D point deliberately wrong
};

struct RansacSceneOptions {
  int markers_x = 4, markers_y = 3;
  double side_m = 0.08, pitch_m = 0.12;
  double noise_px = 0.3;
  double outlier_corner_fraction = 0.0;  // corners replaced by random pixels
  int wrong_id_markers = 0;              // whole markers matched to another marker's 3D corners
  bool symmetric = false;                // dot markers: random cyclic shift per marker
};

/// Builds a random view: target 0.8-2 m away, tilted up to 40 degrees, all corners in the image.
inline RansacScene makeRansacScene(std::mt19937_64& rng, const RansacSceneOptions& o) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  RansacScene s;
  const int n_markers = o.markers_x * o.markers_y;
  std::vector<Eigen::Vector3d> corners_T;  // 4 per marker, map order TL, TR, BR, BL (DESIGN.md)
  for (int j = 0; j < o.markers_y; ++j)
    for (int i = 0; i < o.markers_x; ++i) {
      const Eigen::Vector3d c((i - 0.5 * (o.markers_x - 1)) * o.pitch_m,
                              (j - 0.5 * (o.markers_y - 1)) * o.pitch_m, 0.0);
      const double h = 0.5 * o.side_m;
      corners_T.push_back(c + Eigen::Vector3d(-h, h, 0));
      corners_T.push_back(c + Eigen::Vector3d(h, h, 0));
      corners_T.push_back(c + Eigen::Vector3d(h, -h, 0));
      corners_T.push_back(c + Eigen::Vector3d(-h, -h, 0));
    }
  for (;;) {
    // The target faces the camera (its z towards the viewer), tilted about a random axis in its plane.
    const double tilt = 0.7 * u01(rng), axis_angle = 6.283185307179586 * u01(rng);
    const Eigen::Matrix3d R_tilt =
        Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(axis_angle), std::sin(axis_angle), 0))
            .toRotationMatrix();
    const Eigen::Matrix3d R_face = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Matrix3d R_spin =
        Eigen::AngleAxisd(6.283185307179586 * u01(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.R_C_T = R_face * R_tilt * R_spin;
    const double dist = 0.8 + 1.2 * u01(rng);
    s.t_C_T = Eigen::Vector3d(0.1 * n01(rng), 0.1 * n01(rng), dist);
    bool visible = true;
    for (const auto& p : corners_T) {
      Eigen::Vector2d px;
      if (!projectTestPinhole(&s.camera, s.R_C_T * p + s.t_C_T, &px) || px.x() < 0 || px.y() < 0 ||
          px.x() > s.camera.width - 1 || px.y() > s.camera.height - 1)
        visible = false;
    }
    if (visible) break;
  }
  std::vector<int> wrong_target(n_markers, -1);
  for (int k = 0; k < o.wrong_id_markers; ++k) {
    int m;
    do m = static_cast<int>(u01(rng) * n_markers);
    while (wrong_target[m] >= 0);
    int other;
    do other = static_cast<int>(u01(rng) * n_markers);
    while (other == m);
    wrong_target[m] = other;
  }
  for (int m = 0; m < n_markers; ++m) {
    const int shift = o.symmetric ? static_cast<int>(u01(rng) * 4) : 0;
    s.true_shift.push_back(shift);
    const int map_marker = wrong_target[m] >= 0 ? wrong_target[m] : m;
    for (int k = 0; k < 4; ++k) {
      // Image corner k shows 3D corner (k + shift) mod 4 of marker m; the list pairs it with map corner k.
      const Eigen::Vector3d p_true = corners_T[4 * m + (k + shift) % 4];
      Eigen::Vector2d px;
      projectTestPinhole(&s.camera, s.R_C_T * p_true + s.t_C_T, &px);
      px += o.noise_px * Eigen::Vector2d(n01(rng), n01(rng));
      bool is_outlier = wrong_target[m] >= 0;
      if (u01(rng) < o.outlier_corner_fraction) {
        px = Eigen::Vector2d(u01(rng) * (s.camera.width - 1), u01(rng) * (s.camera.height - 1));
        is_outlier = true;
      }
      Correspondence c;
      c.pixel = {px.x(), px.y()};
      c.setNormalizedImagePoint((px.x() - s.camera.cx) / s.camera.fx, (px.y() - s.camera.cy) / s.camera.fy);
      c.sigma_px = o.noise_px;
      c.setPoint(corners_T[4 * map_marker + k]);
      c.group = 100 + m;
      c.symmetric = o.symmetric;
      s.correspondences.push_back(c);
      s.outlier.push_back(is_outlier);
    }
  }
  return s;
}

}  // namespace fidpose::test
