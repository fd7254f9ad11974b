// SPDX-License-Identifier: Apache-2.0
// P3P micro-benchmark (a program, not a test): prints ns per solve.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "pose/p3p.hpp"

namespace {
std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

int main(int argc, char** argv) {
  const int problems = argc > 1 ? std::atoi(argv[1]) : 2000000;
  fidpose::benchmarkP3PNsPerSolve(nowNs, problems / 10, 1);  // warm-up
  std::int64_t found = 0;
  const double ns = fidpose::benchmarkP3PNsPerSolve(nowNs, problems, 1, &found);
  std::printf("p3p: %d solves, %.1f ns per solve, %.3f solutions per solve\n", problems, ns,
              static_cast<double>(found) / problems);
  return 0;
}
