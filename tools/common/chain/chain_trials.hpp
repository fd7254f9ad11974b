// SPDX-License-Identifier: Apache-2.0
#pragma once
// The honesty harness on images the project did not form: imaging_chain.hpp (OpenCV, no code of
// src/sim) renders a single marker or a grid board at a fresh random pose per trial (0.3-2 m, facing to
// 60 degrees of tilt, anywhere in the field), through one imaging condition (a PSF, a camera's processing,
// JPEG, ...); the real detector and pose stage measure it; pose_score.hpp scores the estimate against the
// truth and its reported covariance, and the corners against their exact projections.

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include "camera/camera_model.hpp"
#include "detect/detector.hpp"
#include "estimate/marker_pose.hpp"
#include "estimate/target_pose.hpp"
#include "map/grid_board.hpp"
#include "map/marker_map.hpp"
#include "tools/common/chain/chain_opencv.hpp"
#include "tools/common/chain/imaging_chain.hpp"
#include "tools/common/chain/pose_score.hpp"

namespace fidpose::tools {

/// One imaging condition of the matrix.
struct ChainCondition {
  std::string name;
  chain::Optics optics;
  chain::Development dev;
  bool distorted = false;       ///< the camera has lens distortion (and the detector is given it)
  bool random_motion = true;    ///< motion blur in a random direction per pose (when optics.motion_px > 0)
  double detector_gamma = 1.0;  ///< the tone curve the detector is told (DetectorParams::tone_gamma)
};

/// The matrix's baseline: a Gaussian PSF of 0.6 px before sampling, 2 grey levels of read noise.
inline ChainCondition baseCondition(std::string name) {
  ChainCondition c;
  c.name = std::move(name);
  c.optics.gauss_sigma_px = 0.6;
  return c;
}

/// The matrix's conditions (docs/imaging_chains.md): the base, then one factor changed per row, then a
/// camera's whole processing.
std::vector<ChainCondition> chainConditions();

/// A cell's seed, from its condition's name and its target (FNV-1a), so that adding a condition leaves
/// the other cells' trials as they were.
std::uint64_t chainCellSeed(const std::string& condition, bool board);

/// The corners of a cell whose marker's side in the image falls in one range: the reported sigma against
/// the error.
struct ChainCornerBin {
  int corners = 0;
  double reported2 = 0;  ///< sum of the reported per-axis variance (sigma^2)
  double actual2 = 0;    ///< sum of the per-axis squared error about the exact projection
  double z2 = 0;         ///< sum of the per-axis squared error over the reported variance
  double outward = 0;    ///< sum of the error along the marker's outward diagonal (its quad growing)
  void add(double sigma, double err2, double outward_px) {
    ++corners;
    reported2 += sigma * sigma;
    actual2 += err2;
    z2 += err2 / (sigma * sigma);
    outward += outward_px;
  }
  [[nodiscard]] double reportedRms() const { return corners > 0 ? std::sqrt(reported2 / corners) : 0.0; }
  [[nodiscard]] double actualRms() const { return corners > 0 ? std::sqrt(actual2 / corners) : 0.0; }
  [[nodiscard]] double zRms() const { return corners > 0 ? std::sqrt(z2 / corners) : 0.0; }
  /// The mean error along the outward diagonal (px): positive when the detected quads are larger than
  /// the exact ones, a bias all four corners of a marker share (which its joint covariance cannot hold).
  [[nodiscard]] double outwardMean() const { return corners > 0 ? outward / corners : 0.0; }
};

/// The ranges of the marker's side in the image (mean of its four sides, px) of ChainStats::by_size:
/// below 30, 30-60, 60-120, above 120.
inline constexpr double kChainSizeEdgesPx[3] = {30.0, 60.0, 120.0};
inline constexpr int kChainSizeBins = 4;
inline int chainSizeBin(double side_px) {
  int b = 0;
  while (b < 3 && side_px >= kChainSizeEdgesPx[b]) ++b;
  return b;
}

/// What one (target, condition) cell measured.
struct ChainStats {
  PoseScore score;
  int trials = 0;
  int poses = 0;
  double reported_sigma_px = 0;  ///< RMS of the detector's per-axis corner sigma over detected corners
  double actual_error_px = 0;    ///< RMS per-axis error of the detected corners about their exact projections
  /// RMS over corners and axes of the error in units of the reported sigma: 1 when the reported corner
  /// sigma predicts the error; above 1 when it is optimistic.
  double corner_z_rms = 0;
  int corners = 0;
  /// The corners by the marker's side in the image (chainSizeBin).
  std::array<ChainCornerBin, kChainSizeBins> by_size{};
  /// Per scored trial: distance (m), tilt (degrees), NEES.
  std::vector<std::array<double, 3>> per_trial;
  /// OpenCV's pipeline on the same images (chain_opencv.hpp), when runChainCase is asked for it.
  PoseScore opencv;
  int opencv_trials_detected = 0;  ///< trials where OpenCV found the target (single: id 7; board: a marker)
  double opencv_error_px = 0;      ///< RMS per-axis error of OpenCV's corners about their exact projections
  int opencv_corners = 0;
};

/// The camera of the matrix: 640 x 480, f = 600 px; with distortion, a moderate barrel lens.
inline chain::Camera chainCamera(bool distorted) {
  chain::Camera c = chain::Camera::pinhole(640, 480, 600.0);
  if (distorted) c.dist = {-0.22, 0.06, 0.0008, -0.0005, 0.0};
  return c;
}
inline CameraModel chainCameraModel(const chain::Camera& c) {
  const double d[5] = {c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]};
  return CameraModel::radTan(c.width, c.height, c.K(0, 0), c.K(1, 1), c.K(0, 2), c.K(1, 2),
                             c.distorted() ? std::span<const double>(d, 5) : std::span<const double>());
}

/// The targets: a 2 x 3 board of DICT_4X4_50 markers of 6 cm with 1.2 cm gaps on a plate reaching 1 cm
/// past them, or one DICT_6X6_250 marker (id 7) of 10 cm with a one-cell white margin.
inline constexpr double kChainBoardSide = 0.06;
inline constexpr double kChainBoardGap = 0.012;
inline constexpr double kChainPlateMargin = 0.01;
inline constexpr double kChainSingleSide = 0.10;

inline cv::Point3d toCv(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
/// Forms the image of the target at pose T_C_T.
inline bool formAt(chain::Renderer& r, const Eigen::Isometry3d& T_C_T, const chain::Optics& optics) {
  const Eigen::Matrix3d m = T_C_T.linear();
  const Eigen::Vector3d t = T_C_T.translation();
  return r.formOptical(
      cv::Matx33d(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)),
      cv::Vec3d(t.x(), t.y(), t.z()), optics);
}
/// A view of an 8-bit grey cv::Mat for the detector.
inline ImageView toView(const cv::Mat& grey) {
  return ImageView{grey.data, grey.cols, grey.rows, static_cast<std::ptrdiff_t>(grey.step)};
}

/// The map of the target and the chain's picture of it.
inline void chainTarget(bool board, MarkerMap* map, chain::Target* target) {
  (void)map->init(16);
  target->elements.clear();
  if (board) {
    (void)makeGridBoard(2, 3, kChainBoardSide, kChainBoardGap, DictionaryId::DICT_4X4_50, 0, map);
    // The plate: one white texel stretched over the markers' extent plus the margin.
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (std::size_t i = 0; i < map->size(); ++i) {
      for (const Eigen::Vector3d& p : map->cornersT(i)) {
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
      }
    }
    const double m = kChainPlateMargin;
    chain::Element plate;
    plate.texture = cv::Mat(1, 1, CV_32F, cv::Scalar(0.9));
    plate.corners_T[0] = {x0 - m, y1 + m, 0};
    plate.corners_T[1] = {x1 + m, y1 + m, 0};
    plate.corners_T[2] = {x1 + m, y0 - m, 0};
    plate.corners_T[3] = {x0 - m, y0 - m, 0};
    target->elements.push_back(plate);
    for (std::size_t i = 0; i < map->size(); ++i) {
      chain::Element e;
      e.texture = chain::markerTexture(static_cast<int>(map->marker(i).dictionary), map->marker(i).id, 0);
      e.surround = 0.9;  // printed on the plate
      for (int k = 0; k < 4; ++k) e.corners_T[k] = toCv(map->cornersT(i)[static_cast<std::size_t>(k)]);
      target->elements.push_back(e);
    }
  } else {
    (void)map->add(
        MapMarker::coded(DictionaryId::DICT_6X6_250, 7, kChainSingleSide, Eigen::Isometry3d::Identity()));
    chain::Element e;
    e.texture = chain::markerTexture(static_cast<int>(DictionaryId::DICT_6X6_250), 7, 1);
    const double half = 0.5 * kChainSingleSide * 10.0 / 8.0;  // 8 cells and a cell of margin each side
    e.corners_T[0] = {-half, half, 0};
    e.corners_T[1] = {half, half, 0};
    e.corners_T[2] = {half, -half, 0};
    e.corners_T[3] = {-half, -half, 0};
    target->elements.push_back(e);
  }
}

/// A random pose of the target: distance 0.3-2 m, tilt 0-60 degrees about a random axis in its plane,
/// a random turn about its normal, its whole outline at least 8 px inside the image.
inline bool randomChainPose(std::mt19937_64& rng, const chain::Camera& cam, const chain::Target& target,
                            Eigen::Isometry3d* T_C_T) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  constexpr double kPi = std::numbers::pi;
  for (int attempt = 0; attempt < 200; ++attempt) {
    const double distance = 0.3 + 1.7 * u01(rng);
    const double tilt = (kPi / 3.0) * u01(rng);
    const double axis_angle = 2.0 * kPi * u01(rng);
    const double spin = 2.0 * kPi * u01(rng);
    // Facing: target x along camera x, target y up (camera -y), target z towards the camera.
    const Eigen::Matrix3d facing = Eigen::Vector3d(1, -1, -1).asDiagonal();
    const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
    const Eigen::Matrix3d R = facing * Eigen::AngleAxisd(tilt, axis).toRotationMatrix() *
                              Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const double half_w = 0.5 * cam.width / cam.K(0, 0), half_h = 0.5 * cam.height / cam.K(1, 1);
    const Eigen::Vector3d dir((2.0 * u01(rng) - 1.0) * 0.7 * half_w, (2.0 * u01(rng) - 1.0) * 0.7 * half_h,
                              1.0);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = distance * dir;
    bool inside = true;
    for (const chain::Element& e : target.elements) {
      for (int k = 0; k < 4 && inside; ++k) {
        for (int s = 0; s < 8 && inside; ++s) {
          const cv::Point3d a = e.corners_T[k], b = e.corners_T[(k + 1) % 4];
          const cv::Point3d q = a + (b - a) * (s / 8.0);
          const Eigen::Vector3d p = T * Eigen::Vector3d(q.x, q.y, q.z);
          if (p.z() <= 0.05) {
            inside = false;
            break;
          }
          std::vector<cv::Point3d> in{{p.x(), p.y(), p.z()}};
          std::vector<cv::Point2d> px;
          cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(cam.K), cv::Mat(cam.dist),
                            px);
          inside = px[0].x >= 8 && px[0].y >= 8 && px[0].x <= cam.width - 9 && px[0].y <= cam.height - 9;
        }
      }
    }
    if (inside) {
      *T_C_T = T;
      return true;
    }
  }
  return false;
}

/// Runs `poses` random poses of (board or single marker, condition), `realisations` noise realisations
/// each, seeds from `seed`; with `with_opencv`, OpenCV's pipeline (chain_opencv.hpp) measures the same
/// images too.
inline ChainStats runChainCase(bool board, const ChainCondition& cond, int poses, int realisations,
                               std::uint64_t seed, bool with_opencv = false) {
  const chain::Camera cam = chainCamera(cond.distorted);
  const CameraModel camera = chainCameraModel(cam);
  MarkerMap map;
  chain::Target target;
  chainTarget(board, &map, &target);
  chain::Renderer renderer(cam, target);

  DetectorParams params;
  params.dictionaries[0] = board ? DictionaryId::DICT_4X4_50 : DictionaryId::DICT_6X6_250;
  params.tone_gamma = cond.detector_gamma;
  Detector detector;
  (void)detector.init(DetectorLimits{}, params);
  if (cond.distorted) (void)detector.setCamera(camera);
  TargetPoseEstimator estimator;
  (void)estimator.init(16);
  const OpenCvPipeline opencv(board, map, cam);

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ChainStats s;
  double reported2 = 0, actual2 = 0, opencv2 = 0, z2 = 0;
  for (int p = 0; p < poses; ++p) {
    Eigen::Isometry3d T;
    if (!randomChainPose(rng, cam, target, &T)) continue;
    chain::Optics optics = cond.optics;
    if (cond.random_motion) optics.motion_angle_rad = 2.0 * std::numbers::pi * u01(rng);
    if (!formAt(renderer, T, optics)) continue;
    ++s.poses;
    const Pose truth = T;
    const double distance = T.translation().norm();
    const double tilt_deg =
        std::acos(std::fabs(T.linear().col(2).dot(T.translation()) / distance)) * 180.0 / std::numbers::pi;
    for (int r = 0; r < realisations; ++r) {
      ++s.trials;
      const cv::Mat grey =
          renderer.develop(cond.dev, seed * 1000003ULL + static_cast<std::uint64_t>(p) * 64 + r);
      if (with_opencv) {
        const OpenCvResult o = opencv.run(grey);
        s.opencv_trials_detected += o.markers.empty() ? 0 : 1;
        for (const OpenCvMarker& m : o.markers) {
          for (std::size_t k = 0; k < 4; ++k) {
            const cv::Point2d exact =
                renderer.project(toCv(map.cornersT(static_cast<std::size_t>(m.map_index))[k]));
            const double ex = m.corners[k].x - exact.x, ey = m.corners[k].y - exact.y;
            opencv2 += 0.5 * (ex * ex + ey * ey);
            ++s.opencv_corners;
          }
        }
        if (o.estimated) (void)s.opencv.add(truth, o.T_C_T, o.cov);
      }
      if (!detector.detect(toView(grey)).ok()) continue;
      const FixedVector<MarkerDetection>& dets = detector.markers();
      for (const MarkerDetection& d : dets) {
        const int i = map.find(d.kind, d.dictionary, d.id);
        if (i < 0) continue;
        double side_px = 0.0;
        for (int k = 0; k < 4; ++k) {
          const Point2 e = d.corners[(k + 1) % 4] - d.corners[k];
          side_px += 0.25 * std::sqrt(dot(e, e));
        }
        ChainCornerBin& bin = s.by_size[static_cast<std::size_t>(chainSizeBin(side_px))];
        const Point2 centre = 0.25 * (d.corners[0] + d.corners[1] + d.corners[2] + d.corners[3]);
        for (int k = 0; k < 4; ++k) {
          const cv::Point2d exact =
              renderer.project(toCv(map.cornersT(static_cast<std::size_t>(i))[static_cast<std::size_t>(k)]));
          const double ex = d.corners[k].x - exact.x, ey = d.corners[k].y - exact.y;
          actual2 += 0.5 * (ex * ex + ey * ey);
          reported2 += d.corner_sigma_px[k] * d.corner_sigma_px[k];
          z2 += 0.5 * (ex * ex + ey * ey) / (d.corner_sigma_px[k] * d.corner_sigma_px[k]);
          const Point2 out = d.corners[k] - centre;
          const double out_norm = std::sqrt(dot(out, out));
          bin.add(d.corner_sigma_px[k], 0.5 * (ex * ex + ey * ey),
                  out_norm > 0.0 ? (ex * out.x + ey * out.y) / out_norm : 0.0);
          ++s.corners;
        }
      }
      if (board) {
        TargetPose tp;
        if (!estimator.estimate(camera, map, dets.data(), static_cast<int>(dets.size()), &tp).ok()) continue;
        s.per_trial.push_back({distance, tilt_deg, s.score.add(truth, tp.refined.T_C_T, tp.refined.cov)});
      } else {
        if (dets.size() != 1 || dets[0].id != 7) continue;
        MarkerPose mp;
        if (!estimateMarkerPose(camera, dets[0], kChainSingleSide, &mp).ok()) continue;
        s.per_trial.push_back({distance, tilt_deg, s.score.add(truth, mp)});
      }
    }
  }
  if (s.corners > 0) {
    s.reported_sigma_px = std::sqrt(reported2 / s.corners);
    s.actual_error_px = std::sqrt(actual2 / s.corners);
    s.corner_z_rms = std::sqrt(z2 / s.corners);
  }
  if (s.opencv_corners > 0) s.opencv_error_px = std::sqrt(opencv2 / s.opencv_corners);
  return s;
}

}  // namespace fidpose::tools
