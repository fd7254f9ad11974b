// SPDX-License-Identifier: Apache-2.0
// Benchmark configurations for benchmarkP3PNsPerSolve (declared in p3p.hpp).
#include "pose/p3p.hpp"

#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "core/random.hpp"

namespace fidpose {

namespace {

// SplitMix64 (core/random.hpp): enough randomness for benchmark configurations.
double uniform01(std::uint64_t& state) { return uniformUnit(splitMix64(state)); }

struct BenchProblem {
  std::array<Eigen::Vector3d, 3> bearings_C;
  std::array<Eigen::Vector3d, 3> points_T;
};

constexpr int kBenchProblems = 256;

}  // namespace

double benchmarkP3PNsPerSolve(MonotonicClockNs clock, int problems, std::uint64_t seed,
                              std::int64_t* solutions_found) {
  if (clock == nullptr || problems <= 0) return -1.0;
  static BenchProblem set[kBenchProblems];  // static: ~37 kB is too much for a small target's stack
  std::uint64_t state = seed;
  for (BenchProblem& pb : set) {
    // Points 1-3 m in front of the camera within a 40 degree half-angle cone, target frame rotated and
    // shifted by a random pose.
    const Eigen::Vector3d axis(uniform01(state) - 0.5, uniform01(state) - 0.5, uniform01(state) - 0.5);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(3.0 * uniform01(state), axis.normalized()).toRotationMatrix();
    const Eigen::Vector3d t(uniform01(state), uniform01(state), 2.0 * uniform01(state));
    for (int i = 0; i < 3; ++i) {
      const double depth = 1.0 + 2.0 * uniform01(state);
      const double theta = 0.7 * std::sqrt(uniform01(state)), phi = 6.283185307179586 * uniform01(state);
      const Eigen::Vector3d y(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      pb.bearings_C[i] = y;
      pb.points_T[i] = R.transpose() * (depth * y - t);
    }
  }
  std::int64_t found = 0;
  P3PSolutions sols;
  const std::int64_t start = clock();
  for (int i = 0; i < problems; ++i) {
    const BenchProblem& pb = set[i % kBenchProblems];
    solveP3P(pb.bearings_C, pb.points_T, &sols);
    found += sols.count;
  }
  const std::int64_t stop = clock();
  if (solutions_found != nullptr) *solutions_found = found;
  return static_cast<double>(stop - start) / problems;
}

}  // namespace fidpose
