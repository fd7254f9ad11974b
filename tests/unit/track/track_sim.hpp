// SPDX-License-Identifier: Apache-2.0
#pragma once
// Synthetic sequences for the tracker's tests: a board of coded markers, trajectories of T_C_T, and corner
// measurements with known, correlated 8x8 covariances.

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "camera/camera_model.hpp"
#include "detect/detection.hpp"
#include "geometry/pose.hpp"
#include "geometry/so3.hpp"
#include "map/grid_board.hpp"
#include "map/marker_map.hpp"
#include "support/render_fixture.hpp"

namespace fidpose::test {

inline const CameraModel& trackCamera() { return boardCamera(); }

/// A 3x4 board of 5 cm DICT_6X6_250 markers with 1 cm gaps, centred.
inline void makeTrackBoard(MarkerMap* map) {
  map->init(64);
  makeGridBoard(3, 4, 0.05, 0.01, DictionaryId::DICT_6X6_250, 0, map);
}

/// One frame of a sequence: its time and the true T_C_T.
struct TruthFrame {
  std::int64_t t_us = 0;
  Pose T_C_T = Pose::Identity();
};

/// The constant-velocity model itself: white accelerations of the given densities (m^2/s^3, rad^2/s^3),
/// sampled exactly per step, velocities and the step's rotation in the camera frame.
inline std::vector<TruthFrame> randomMotion(int frames, double dt, double accel_psd, double angular_psd,
                                            std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Pose T = boardFacingPose(0.9, 0.3);
  Eigen::Vector3d v(0.02, -0.01, 0.03), w(0.02, 0.05, -0.03);
  std::vector<TruthFrame> out;
  for (int k = 0; k < frames; ++k) {
    out.push_back({static_cast<std::int64_t>(std::llround(k * dt * 1e6)), T});
    // Per axis (position, velocity) ~ N(0, q [[dt^3/3, dt^2/2], [dt^2/2, dt]]) via its Cholesky factor.
    const double l00 = std::sqrt(dt * dt * dt / 3.0);
    const double l10 = (dt * dt / 2.0) / l00;
    const double l11 = std::sqrt(dt - l10 * l10);
    Eigen::Vector3d dp, dv, dth, dw;
    for (int a = 0; a < 3; ++a) {
      const double z0 = n01(rng), z1 = n01(rng), z2 = n01(rng), z3 = n01(rng);
      dp[a] = std::sqrt(accel_psd) * l00 * z0;
      dv[a] = std::sqrt(accel_psd) * (l10 * z0 + l11 * z1);
      dth[a] = std::sqrt(angular_psd) * l00 * z2;
      dw[a] = std::sqrt(angular_psd) * (l10 * z2 + l11 * z3);
    }
    T.translation() += v * dt + dp;
    T.linear() = expSO3(w * dt + dth) * T.linear();
    v += dv;
    w += dw;
  }
  return out;
}

/// Constant speed with a gentle turn: the board goes round a circle of 20 cm radius in the x-z plane at
/// 3 cm/s (centred 1.1 m away) while it sways by -/+ 0.4 rad about a tilted axis (at most 0.04 rad/s).
inline std::vector<TruthFrame> gentleTurn(int frames, double dt) {
  std::vector<TruthFrame> out;
  const Pose T0 = boardFacingPose(0.9, 0.2);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1.0, 0.3).normalized();
  for (int k = 0; k < frames; ++k) {
    const double t = k * dt;
    const double phi = 0.15 * t;
    Pose T = T0;
    T.translation() += Eigen::Vector3d(0.2 * std::sin(phi), 0.0, 0.2 * (1.0 - std::cos(phi)));
    T.linear() = expSO3(0.4 * std::sin(0.1 * t) * axis) * T0.linear();
    out.push_back({static_cast<std::int64_t>(std::llround(t * 1e6)), T});
  }
  return out;
}

/// A rotation stage: the board swings -/+ 35 deg about a vertical axis 8 cm behind it, sinusoidally at up
/// to 5 deg/s.
inline std::vector<TruthFrame> rotationStage(int frames, double dt) {
  std::vector<TruthFrame> out;
  const Pose T_C_S = makePose(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                              Eigen::Vector3d(0.0, 0.02, 0.8));  // stage frame: y down in the image
  const Pose T_S_T = makePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.08));
  const double rate = 5.0 * M_PI / 180.0, amplitude = 35.0 * M_PI / 180.0;
  const double omega = rate / amplitude;
  for (int k = 0; k < frames; ++k) {
    const double t = k * dt;
    const Pose stage = makePose(
        Eigen::AngleAxisd(amplitude * std::sin(omega * t), Eigen::Vector3d::UnitY()).toRotationMatrix(),
        Eigen::Vector3d::Zero());
    out.push_back({static_cast<std::int64_t>(std::llround(t * 1e6)), T_C_S * stage * T_S_T});
  }
  return out;
}

/// `truth` perturbed by the motion model's own process: white accelerations of the given densities
/// (m^2/s^3, rad^2/s^3) integrated from rest and applied on the left, in the camera frame (vibration,
/// unsteady hands).
inline std::vector<TruthFrame> withMotionNoise(std::vector<TruthFrame> truth, double accel_psd,
                                               double angular_psd, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = p, th = p, w = p;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (k > 0) {
      const double dt = 1e-6 * static_cast<double>(truth[k].t_us - truth[k - 1].t_us);
      const double l00 = std::sqrt(dt * dt * dt / 3.0);
      const double l10 = (dt * dt / 2.0) / l00;
      const double l11 = std::sqrt(dt - l10 * l10);
      for (int a = 0; a < 3; ++a) {
        const double z0 = n01(rng), z1 = n01(rng), z2 = n01(rng), z3 = n01(rng);
        p[a] += v[a] * dt + std::sqrt(accel_psd) * l00 * z0;
        v[a] += std::sqrt(accel_psd) * (l10 * z0 + l11 * z1);
        th[a] += w[a] * dt + std::sqrt(angular_psd) * l00 * z2;
        w[a] += std::sqrt(angular_psd) * (l10 * z2 + l11 * z3);
      }
    }
    Pose& T = truth[k].T_C_T;
    T.linear() = expSO3(th) * T.linear();
    T.translation() += p;
  }
  return truth;
}

/// The joint covariance of a marker's 8 corner coordinates used for the synthetic noise: sigma^2 on the
/// diagonal, correlation 0.3 between the same axis of neighbouring corners (as a shared side gives).
inline Eigen::Matrix<double, 8, 8> cornerCovariance(double sigma_px) {
  Eigen::Matrix<double, 8, 8> C = Eigen::Matrix<double, 8, 8>::Identity();
  for (int c = 0; c < 4; ++c) {
    const int n = (c + 1) % 4;
    for (int a = 0; a < 2; ++a) C(2 * c + a, 2 * n + a) = C(2 * n + a, 2 * c + a) = 0.3;
  }
  return sigma_px * sigma_px * C;
}

/// Detections of every map marker in view from T_C_T, corners with Gaussian noise of covariance
/// cornerCovariance(sigma_px), the covariance filled in.
inline std::vector<MarkerDetection> observe(const MarkerMap& map, const Pose& T_C_T, double sigma_px,
                                            std::mt19937_64* rng) {
  const CameraModel& camera = trackCamera();
  const Eigen::Matrix<double, 8, 8> C = cornerCovariance(sigma_px);
  const Eigen::Matrix<double, 8, 8> L = C.llt().matrixL();
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<MarkerDetection> out;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const MapMarker& m = map.marker(i);
    MarkerDetection d;
    d.kind = m.kind;
    d.dictionary = m.dictionary;
    d.id = m.id;
    Eigen::Matrix<double, 8, 1> z;
    for (int a = 0; a < 8; ++a) z[a] = n01(*rng);
    const Eigen::Matrix<double, 8, 1> noise = L * z;
    bool visible = true;
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector2d px;
      visible = visible && camera.project(T_C_T * map.cornersT(i)[static_cast<std::size_t>(c)], &px) &&
                px.x() >= 0 && px.y() >= 0 && px.x() <= camera.width() - 1 && px.y() <= camera.height() - 1;
      if (!visible) break;
      d.corners[c] = {px.x() + noise[2 * c], px.y() + noise[2 * c + 1]};
      d.corner_sigma_px[c] = sigma_px;
      d.corner_cov_px2[c][0] = C(2 * c, 2 * c);
      d.corner_cov_px2[c][2] = C(2 * c + 1, 2 * c + 1);
    }
    if (!visible) continue;
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 8; ++c) d.corners_cov_px2[r][c] = C(r, c);
    }
    out.push_back(d);
  }
  return out;
}

}  // namespace fidpose::test
