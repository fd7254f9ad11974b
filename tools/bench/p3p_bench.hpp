// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fidpose::tools {

/// One P3P solver over the benchmark's problems (a fixed cycle of 256 seeded noiseless configurations:
/// points 1-3 m in front of the camera inside a 40 degree half-angle cone, the target frame at a random
/// pose).
struct P3PBenchRow {
  std::string method;                ///< "fidpose", "opencv-p3p", "opencv-ap3p"
  int solves = 0;                    ///< calls timed
  double ns_per_solve = 0.0;         ///< mean wall time of one call, nanoseconds
  double solutions_per_solve = 0.0;  ///< mean number of poses returned
  double truth_found = 0.0;          ///< fraction of calls with a pose within 1e-6 (m, rad) of the truth
  double time_ratio = 0.0;           ///< this method's time / fidpose's
};

/// Everything the P3P section of `fidpose bench` measured: fidpose's solveP3P (Lambda Twist) first, then
/// OpenCV's cv::solveP3P (SOLVEPNP_P3P, SOLVEPNP_AP3P) on the same problems, in the same run.
struct P3PBenchResult {
  std::vector<P3PBenchRow> rows;
};

/// Mean nanoseconds per fidpose P3P solve over `solves` calls (after a warm-up of a tenth of them).
double fidposeP3PNsPerSolve(int solves, std::uint64_t seed);

/// Runs the P3P section single-threaded: `solves` calls per method, each after a warm-up.
P3PBenchResult runP3PBench(int solves, std::uint64_t seed);

/// The table and how it was measured.
std::string p3pBenchText(const P3PBenchResult& result);

/// JSON lines: one {"p3p_row": ...} per row.
std::string p3pBenchJson(const P3PBenchResult& result);

}  // namespace fidpose::tools
