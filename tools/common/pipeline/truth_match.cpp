// SPDX-License-Identifier: Apache-2.0
#include "tools/common/pipeline/truth_match.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fidpose::tools {

namespace {

Point2 centre(const LabelledQuad& q) {
  Point2 c;
  for (const Point2& p : q.corners) c = c + 0.25 * p;
  return c;
}

double meanSide(const LabelledQuad& q) {
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Point2 d = q.corners[(k + 1) % 4] - q.corners[k];
    sum += std::sqrt(dot(d, d));
  }
  return sum / 4.0;
}

struct Pair {
  std::size_t truth;
  std::size_t found;
  double distance;
};

}  // namespace

double MatchScore::cornerRmsPx() const {
  return corners ? std::sqrt(corner_sq_err_sum / corners) : std::numeric_limits<double>::quiet_NaN();
}

MatchScore& MatchScore::operator+=(const MatchScore& other) {
  truth_markers += other.truth_markers;
  matched += other.matched;
  false_positives += other.false_positives;
  corner_sq_err_sum += other.corner_sq_err_sum;
  corners += other.corners;
  max_corner_err = std::max(max_corner_err, other.max_corner_err);
  sum_dx += other.sum_dx;
  sum_dy += other.sum_dy;
  return *this;
}

MatchScore matchToTruth(const std::vector<LabelledQuad>& truth, const std::vector<LabelledQuad>& found,
                        bool any_rotation) {
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const Point2 ct = centre(truth[t]);
    const double gate = 0.5 * meanSide(truth[t]);
    for (std::size_t f = 0; f < found.size(); ++f) {
      if (found[f].id != truth[t].id) continue;
      const Point2 d = centre(found[f]) - ct;
      const double distance = std::sqrt(dot(d, d));
      if (distance <= gate) pairs.push_back({t, f, distance});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });

  MatchScore score;
  score.truth_markers = static_cast<int>(truth.size());
  std::vector<bool> truth_used(truth.size(), false), found_used(found.size(), false);
  for (const Pair& p : pairs) {
    if (truth_used[p.truth] || found_used[p.found]) continue;
    truth_used[p.truth] = found_used[p.found] = true;
    ++score.matched;
    const auto& tc = truth[p.truth].corners;
    const auto& fc = found[p.found].corners;
    int best_shift = 0;
    if (any_rotation) {
      double best = std::numeric_limits<double>::infinity();
      for (int s = 0; s < 4; ++s) {
        double sum = 0.0;
        for (int k = 0; k < 4; ++k) {
          const Point2 d = fc[(k + s) % 4] - tc[k];
          sum += dot(d, d);
        }
        if (sum < best) {
          best = sum;
          best_shift = s;
        }
      }
    }
    for (int k = 0; k < 4; ++k) {
      const Point2 d = fc[(k + best_shift) % 4] - tc[k];
      const double sq = dot(d, d);
      score.corner_sq_err_sum += sq;
      score.max_corner_err = std::max(score.max_corner_err, std::sqrt(sq));
      score.sum_dx += d.x;
      score.sum_dy += d.y;
      ++score.corners;
    }
  }
  for (const bool used : found_used) {
    if (!used) ++score.false_positives;
  }
  return score;
}

}  // namespace fidpose::tools
