// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/pose_bench.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include <opencv2/calib3d.hpp>

#include "estimate/marker_pose.hpp"
#include "estimate/target_pose.hpp"
#include "geometry/pose_error.hpp"
#include "map/grid_board.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "tools/bench/p3p_bench.hpp"
#include "tools/bench/pose_problems.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

namespace {

constexpr double kRadToDeg = 57.29577951308232;
constexpr double kChi2Six95 = 12.592;   ///< 95 % quantile of a chi-square with 6 degrees of freedom
constexpr double kChi2Six999 = 22.458;  ///< 99.9 % quantile
constexpr int kP3PSolves = 200000;

/// One method's answer to one problem: a pose (and covariance) or nothing.
struct Estimate {
  std::optional<Pose> T_C_T;
  std::optional<PoseCovariance> cov;
  bool ambiguous = false;
  /// The other solution of a single marker's planar pair, when the method gives one.
  std::optional<Pose> T_alt;
  std::optional<PoseCovariance> cov_alt;
};

/// A method under test: solves problem `p`; its wall time is measured around the call.
using PoseMethod = std::function<Estimate(const PoseProblem& p)>;

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

/// The OpenCV side of one problem: inputs converted before timing, so that every method is timed on its
/// solver alone.
struct OpenCvInputs {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
};

std::vector<OpenCvInputs> toOpenCv(const std::vector<PoseProblem>& problems) {
  std::vector<OpenCvInputs> out(problems.size());
  for (std::size_t i = 0; i < problems.size(); ++i) {
    for (const Eigen::Vector3d& p : problems[i].points_T) out[i].object.emplace_back(p.x(), p.y(), p.z());
    for (const Eigen::Vector2d& px : problems[i].pixels) out[i].image.emplace_back(px.x(), px.y());
  }
  return out;
}

Pose poseFromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  const Eigen::Vector3d r(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
  const double angle = r.norm();
  const Eigen::Matrix3d R =
      angle > 0.0 ? Eigen::AngleAxisd(angle, r / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  return makePose(R, Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
}

/// Runs `method` on every problem (after one untimed warm-up call) and summarises time and error.
PoseBenchRow measure(const std::string& case_label, const std::string& name,
                     const std::vector<PoseProblem>& problems, const PoseMethod& method) {
  PoseBenchRow row;
  row.case_label = case_label;
  row.method = name;
  row.problems = static_cast<int>(problems.size());
  method(problems.front());
  std::vector<double> times_us, t_err_mm, r_err_deg;
  double nees_sum = 0.0;
  int with_cov = 0, inside95 = 0, confident = 0;
  for (const PoseProblem& p : problems) {
    const std::int64_t t0 = platform::monotonicNs();
    const Estimate e = method(p);
    const std::int64_t t1 = platform::monotonicNs();
    times_us.push_back(static_cast<double>(t1 - t0) * 1e-3);
    if (!e.T_C_T) {
      ++row.failures;
      continue;
    }
    const Eigen::Matrix<double, 6, 1> err = poseError(p.T_C_T, *e.T_C_T);
    t_err_mm.push_back(err.head<3>().norm() * 1e3);
    r_err_deg.push_back(err.tail<3>().norm() * kRadToDeg);
    if (e.cov) {
      ++with_cov;
      if (e.ambiguous) {
        ++row.ambiguous;
        continue;
      }
      const double nees = err.dot(e.cov->ldlt().solve(err));
      nees_sum += nees;
      inside95 += nees <= kChi2Six95;
      ++confident;
      if (nees > kChi2Six999) {
        ++row.confident_outliers;
        if (e.T_alt && e.cov_alt) {
          const Eigen::Matrix<double, 6, 1> err_alt = poseError(p.T_C_T, *e.T_alt);
          row.confident_flips += err_alt.dot(e.cov_alt->ldlt().solve(err_alt)) < nees;
        }
      }
    }
  }
  row.median_us = quantile(times_us, 0.5);
  row.t_err_mm_median = quantile(t_err_mm, 0.5);
  row.t_err_mm_p95 = quantile(t_err_mm, 0.95);
  row.r_err_deg_median = quantile(r_err_deg, 0.5);
  row.r_err_deg_p95 = quantile(r_err_deg, 0.95);
  row.has_covariance = with_cov > 0;
  row.with_covariance = with_cov;
  row.confident = confident;
  if (confident > 0) {
    row.nees_mean = nees_sum / confident;
    row.coverage95 = static_cast<double>(inside95) / confident;
  }
  return row;
}

/// An OpenCV cv::solvePnP method (no initial guess) on the problems' flat corner lists.
PoseMethod openCvSolvePnP(const std::vector<OpenCvInputs>& inputs, const std::vector<PoseProblem>& problems,
                          const cv::Mat& K, const cv::Mat& dist, int flag) {
  return [&inputs, &problems, K, dist, flag](const PoseProblem& p) {
    const OpenCvInputs& in = inputs[static_cast<std::size_t>(&p - problems.data())];
    cv::Mat rvec, tvec;
    Estimate e;
    if (cv::solvePnP(in.object, in.image, K, dist, rvec, tvec, false, flag))
      e.T_C_T = poseFromRvecTvec(rvec, tvec);
    return e;
  };
}

/// cv::solvePnPRansac with its defaults (ITERATIVE, 100 iterations, 8 px threshold, confidence 0.99).
PoseMethod openCvRansac(const std::vector<OpenCvInputs>& inputs, const std::vector<PoseProblem>& problems,
                        const cv::Mat& K, const cv::Mat& dist) {
  return [&inputs, &problems, K, dist](const PoseProblem& p) {
    const OpenCvInputs& in = inputs[static_cast<std::size_t>(&p - problems.data())];
    cv::Mat rvec, tvec;
    std::vector<int> inliers;
    Estimate e;
    if (cv::solvePnPRansac(in.object, in.image, K, dist, rvec, tvec, false, 100, 8.0F, 0.99, inliers,
                           cv::SOLVEPNP_ITERATIVE)) {
      e.T_C_T = poseFromRvecTvec(rvec, tvec);
    }
    return e;
  };
}

void setRatios(std::vector<PoseBenchRow>& rows, std::size_t first) {
  const PoseBenchRow& ours = rows[first];
  for (std::size_t i = first; i < rows.size(); ++i) {
    rows[i].time_ratio = rows[i].median_us / ours.median_us;
    rows[i].t_err_ratio = rows[i].t_err_mm_median / ours.t_err_mm_median;
    rows[i].r_err_ratio = rows[i].r_err_deg_median / ours.r_err_deg_median;
  }
}

std::vector<PoseBenchRow> boardCase(const CameraModel& camera, const cv::Mat& K, const cv::Mat& dist,
                                    int count, std::uint64_t seed) {
  MarkerMap map;
  if (!map.init(16).ok() || !makeGridBoard(3, 4, 0.05, 0.01, DictionaryId::DICT_6X6_250, 0, &map).ok())
    throw ToolError("pose bench: cannot build the board");
  PoseProblemSpec spec;  // 0.5-2 m, tilt up to 45 degrees
  const std::vector<PoseProblem> problems = makePoseProblems(camera, map, spec, count, seed);
  if (problems.empty()) throw ToolError("pose bench: no board problem fits the image");
  const std::vector<OpenCvInputs> inputs = toOpenCv(problems);
  TargetPoseEstimator estimator;
  if (!estimator.init(16).ok()) throw ToolError("pose bench: cannot create the target pose estimator");

  const std::string label = "board 12 markers / 48 corners";
  std::vector<PoseBenchRow> rows;
  rows.push_back(measure(label, "fidpose", problems, [&](const PoseProblem& p) {
    TargetPose pose;
    Estimate e;
    if (estimator.estimate(camera, map, p.detections.data(), static_cast<int>(p.detections.size()), &pose)
            .ok()) {
      e.T_C_T = pose.refined.T_C_T;
      e.cov = pose.refined.cov;
    }
    return e;
  }));
  rows.push_back(measure(label, "opencv-iterative", problems,
                         openCvSolvePnP(inputs, problems, K, dist, cv::SOLVEPNP_ITERATIVE)));
  rows.push_back(measure(label, "opencv-sqpnp", problems,
                         openCvSolvePnP(inputs, problems, K, dist, cv::SOLVEPNP_SQPNP)));
  rows.push_back(measure(label, "opencv-ransac", problems, openCvRansac(inputs, problems, K, dist)));
  setRatios(rows, 0);
  return rows;
}

std::vector<PoseBenchRow> singleCase(const CameraModel& camera, const cv::Mat& K, const cv::Mat& dist,
                                     int count, std::uint64_t seed) {
  constexpr double kSide = 0.05;
  MarkerMap map;
  if (!map.init(1).ok() ||
      !map.add(MapMarker::coded(DictionaryId::DICT_6X6_250, 0, kSide, Eigen::Isometry3d::Identity())).ok())
    throw ToolError("pose bench: cannot build the single marker");
  PoseProblemSpec spec;
  spec.distance_min_m = 0.3;
  spec.distance_max_m = 1.0;
  spec.max_tilt_rad = 1.047;  // 60 degrees
  const std::vector<PoseProblem> problems = makePoseProblems(camera, map, spec, count, seed);
  if (problems.empty()) throw ToolError("pose bench: no single-marker problem fits the image");
  const std::vector<OpenCvInputs> inputs = toOpenCv(problems);

  const std::string label = "single marker";
  std::vector<PoseBenchRow> rows;
  rows.push_back(measure(label, "fidpose", problems, [&](const PoseProblem& p) {
    MarkerPose pose;
    Estimate e;
    if (estimateMarkerPose(camera, p.detections.front(), kSide, &pose).ok()) {
      e.T_C_T = pose.best.T_C_T;
      e.cov = pose.best.cov;
      e.ambiguous = pose.ambiguous;
      if (pose.has_alternative) {
        e.T_alt = pose.alternative.T_C_T;
        e.cov_alt = pose.alternative.cov;
      }
    }
    return e;
  }));
  rows.push_back(measure(label, "opencv-ippe-square", problems,
                         openCvSolvePnP(inputs, problems, K, dist, cv::SOLVEPNP_IPPE_SQUARE)));
  rows.push_back(measure(label, "opencv-iterative", problems,
                         openCvSolvePnP(inputs, problems, K, dist, cv::SOLVEPNP_ITERATIVE)));
  rows.push_back(measure(label, "opencv-sqpnp", problems,
                         openCvSolvePnP(inputs, problems, K, dist, cv::SOLVEPNP_SQPNP)));
  setRatios(rows, 0);
  return rows;
}

}  // namespace

PoseBenchResult runPoseBench(int problems, std::uint64_t seed) {
  PoseBenchResult result;
  result.problems = problems;
  result.p3p_ns = fidposeP3PNsPerSolve(kP3PSolves, seed);

  const CameraModel camera = poseBenchCamera();
  const cv::Mat K =
      (cv::Mat_<double>(3, 3) << camera.fx(), 0.0, camera.cx(), 0.0, camera.fy(), camera.cy(), 0.0, 0.0, 1.0);
  cv::Mat dist(1, camera.coefficientCount(), CV_64F);
  for (int i = 0; i < camera.coefficientCount(); ++i)
    dist.at<double>(i) = camera.coefficients()[static_cast<std::size_t>(i)];

  result.rows = boardCase(camera, K, dist, problems, seed * 2 + 1);
  const std::vector<PoseBenchRow> single = singleCase(camera, K, dist, problems, seed * 2 + 2);
  result.rows.insert(result.rows.end(), single.begin(), single.end());
  result.targets = poseBenchTargets(result);
  return result;
}

}  // namespace fidpose::tools
