// SPDX-License-Identifier: Apache-2.0
// The P3P benchmark of `fidpose bench --p3p` and of the pose section (declared in p3p_bench.hpp).
#include "tools/bench/p3p_bench.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/random.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "pose/p3p.hpp"
#include "tools/common/io/json_writer.hpp"

namespace fidpose::tools {

namespace {

constexpr int kProblems = 256;
/// A returned pose is the truth when it is this close to it (metres, radians); the problems are noiseless.
constexpr double kTruthTolerance = 1e-6;

struct P3PProblem {
  std::array<Eigen::Vector3d, 3> bearings_C;
  std::array<Eigen::Vector3d, 3> points_T;
  Eigen::Matrix3d R_C_T;
  Eigen::Vector3d t_C_T;
};

double uniform01(std::uint64_t& state) { return uniformUnit(splitMix64(state)); }

std::vector<P3PProblem> makeProblems(std::uint64_t seed) {
  std::vector<P3PProblem> problems(kProblems);
  std::uint64_t state = seed;
  for (P3PProblem& pb : problems) {
    const Eigen::Vector3d axis(uniform01(state) - 0.5, uniform01(state) - 0.5, uniform01(state) - 0.5);
    pb.R_C_T = Eigen::AngleAxisd(3.0 * uniform01(state), axis.normalized()).toRotationMatrix();
    pb.t_C_T = Eigen::Vector3d(uniform01(state), uniform01(state), 2.0 * uniform01(state));
    for (int i = 0; i < 3; ++i) {
      const double depth = 1.0 + 2.0 * uniform01(state);
      const double theta = 0.7 * std::sqrt(uniform01(state)), phi = 2.0 * M_PI * uniform01(state);
      const Eigen::Vector3d y(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      pb.bearings_C[i] = y;
      pb.points_T[i] = pb.R_C_T.transpose() * (depth * y - pb.t_C_T);
    }
  }
  return problems;
}

bool isTruth(const P3PProblem& pb, const Eigen::Matrix3d& R_C_T, const Eigen::Vector3d& t_C_T) {
  const double angle = Eigen::AngleAxisd(R_C_T * pb.R_C_T.transpose()).angle();
  return angle < kTruthTolerance && (t_C_T - pb.t_C_T).norm() < kTruthTolerance;
}

/// One solver call on a problem: the number of poses and whether one of them is the truth.
struct SolveOutcome {
  int solutions = 0;
  bool truth = false;
};
using P3PSolver = std::function<SolveOutcome(const P3PProblem&)>;

SolveOutcome solveFidpose(const P3PProblem& pb) {
  P3PSolutions sols;
  solveP3P(pb.bearings_C, pb.points_T, &sols);
  SolveOutcome out{sols.count, false};
  for (int i = 0; i < sols.count; ++i) {
    out.truth = out.truth || isTruth(pb, sols.solutions[i].R_C_T, sols.solutions[i].t_C_T);
  }
  return out;
}

/// cv::solveP3P as a caller uses it: points and normalised image points (camera matrix identity).
P3PSolver openCvSolver(int flags) {
  return [flags](const P3PProblem& pb) {
    std::vector<cv::Point3d> object(3);
    std::vector<cv::Point2d> image(3);
    for (int i = 0; i < 3; ++i) {
      object[i] = {pb.points_T[i].x(), pb.points_T[i].y(), pb.points_T[i].z()};
      image[i] = {pb.bearings_C[i].x() / pb.bearings_C[i].z(), pb.bearings_C[i].y() / pb.bearings_C[i].z()};
    }
    std::vector<cv::Mat> rvecs, tvecs;
    const int n = cv::solveP3P(object, image, cv::Mat::eye(3, 3, CV_64F), cv::Mat(), rvecs, tvecs, flags);
    SolveOutcome out{n, false};
    for (int i = 0; i < n; ++i) {
      cv::Mat R_cv;
      cv::Rodrigues(rvecs[static_cast<std::size_t>(i)], R_cv);
      Eigen::Matrix3d R;
      Eigen::Vector3d t;
      cv::cv2eigen(R_cv, R);
      cv::cv2eigen(tvecs[static_cast<std::size_t>(i)], t);
      out.truth = out.truth || isTruth(pb, R, t);
    }
    return out;
  };
}

/// Times `solves` calls of `solver` (cycling over the problems) after a warm-up of a tenth of them. The
/// outcomes are summed inside the timed loop, which keeps the work observable (the check against the
/// truth is timed too, the same for every method and small beside a solve).
P3PBenchRow measure(const std::string& method, const P3PSolver& solver,
                    const std::vector<P3PProblem>& problems, int solves) {
  for (int i = 0; i < solves / 10; ++i) solver(problems[static_cast<std::size_t>(i % kProblems)]);
  std::int64_t solutions = 0, truth = 0;
  const std::int64_t start = platform::monotonicNs();
  for (int i = 0; i < solves; ++i) {
    const SolveOutcome o = solver(problems[static_cast<std::size_t>(i % kProblems)]);
    solutions += o.solutions;
    truth += o.truth ? 1 : 0;
  }
  const std::int64_t stop = platform::monotonicNs();
  P3PBenchRow row;
  row.method = method;
  row.solves = solves;
  row.ns_per_solve = static_cast<double>(stop - start) / solves;
  row.solutions_per_solve = static_cast<double>(solutions) / solves;
  row.truth_found = static_cast<double>(truth) / solves;
  return row;
}

}  // namespace

double fidposeP3PNsPerSolve(int solves, std::uint64_t seed) {
  return measure("fidpose", &solveFidpose, makeProblems(seed), solves).ns_per_solve;
}

P3PBenchResult runP3PBench(int solves, std::uint64_t seed) {
  const std::vector<P3PProblem> problems = makeProblems(seed);
  P3PBenchResult result;
  result.rows.push_back(measure("fidpose", &solveFidpose, problems, solves));
  result.rows.push_back(measure("opencv-p3p", openCvSolver(cv::SOLVEPNP_P3P), problems, solves));
  result.rows.push_back(measure("opencv-ap3p", openCvSolver(cv::SOLVEPNP_AP3P), problems, solves));
  for (P3PBenchRow& row : result.rows) row.time_ratio = row.ns_per_solve / result.rows.front().ns_per_solve;
  return result;
}

std::string p3pBenchText(const P3PBenchResult& result) {
  std::string out =
      "P3P: noiseless problems, the same for every method, one thread (a cycle of 256: points 1-3 m away\n"
      "inside a 40 degree half-angle cone, the target at a random pose)\n";
  char buf[200];
  std::snprintf(buf, sizeof buf, "%-12s %9s %10s %7s %14s %12s\n", "method", "solves", "ns/solve", "time x",
                "poses/solve", "truth found");
  out += buf;
  for (const P3PBenchRow& r : result.rows) {
    std::snprintf(buf, sizeof buf, "%-12s %9d %10.1f %7.2f %14.3f %11.2f%%\n", r.method.c_str(), r.solves,
                  r.ns_per_solve, r.time_ratio, r.solutions_per_solve, 100.0 * r.truth_found);
    out += buf;
  }
  out +=
      "time x: the method's time / fidpose's (OpenCV's includes its cv::Mat in and out, as a caller pays "
      "it)\n"
      "truth found: the calls with a pose within 1e-6 m and rad of the truth\n";
  return out;
}

std::string p3pBenchJson(const P3PBenchResult& result) {
  std::string out;
  for (const P3PBenchRow& r : result.rows) {
    JsonWriter w;
    w.beginObject().key("p3p_row").beginObject();
    w.key("method").string(r.method);
    w.key("solves").number(r.solves);
    w.key("ns_per_solve").number(r.ns_per_solve, 2);
    w.key("solutions_per_solve").number(r.solutions_per_solve, 4);
    w.key("truth_found").number(r.truth_found, 4);
    w.key("time_ratio").number(r.time_ratio, 3);
    w.endObject().endObject();
    out += w.str() + "\n";
  }
  return out;
}

}  // namespace fidpose::tools
