// SPDX-License-Identifier: Apache-2.0
#include "sim/marker_truth.hpp"

#include <algorithm>
#include <cmath>

#include "sim/dot_marker.hpp"

namespace fidpose {

int markerGridCells(const MarkerItem& marker) {
  if (marker.style == MarkerStyle::kDots) return 8;
  return dictionary(marker.dictionary).marker_size + 2;
}

MarkerTruth markerTruth(const MarkerItem& marker, int index, const PinholeRadtan& camera) {
  MarkerTruth t;
  t.index = index;
  t.style = marker.style;
  t.dictionary = marker.dictionary;
  t.id = marker.id;
  const double half = 0.5 * marker.side_m;
  const int grid = markerGridCells(marker);
  const double inner_half = marker.style == MarkerStyle::kDots
                                ? half * (1.0 - 2.0 * kDotFrameWidth)
                                : half * static_cast<double>(grid - 2) / static_cast<double>(grid);
  static constexpr double kSx[4] = {-1, 1, 1, -1};
  static constexpr double kSy[4] = {1, 1, -1, -1};
  t.in_front = true;
  t.inside = true;
  t.border_margin_px = 1e300;
  const double max_x = camera.width - 1.0;
  const double max_y = camera.height - 1.0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = marker.T_C_M * Eigen::Vector3d(kSx[i] * half, kSy[i] * half, 0.0);
    const Eigen::Vector3d q = marker.T_C_M * Eigen::Vector3d(kSx[i] * inner_half, kSy[i] * inner_half, 0.0);
    if (!camera.project(p, &t.corners[i]) || !camera.project(q, &t.inner_corners[i])) {
      t.in_front = false;
      continue;
    }
    const Point2 c = t.corners[i];
    const double margin = std::min({c.x, c.y, max_x - c.x, max_y - c.y});
    t.border_margin_px = std::min(t.border_margin_px, margin);
  }
  if (!t.in_front) {
    t.inside = false;
    t.border_margin_px = -1.0;
  } else {
    t.inside = t.border_margin_px >= 0.0;
    double perimeter = 0.0;
    for (int i = 0; i < 4; ++i) {
      const Point2 d = t.corners[(i + 1) % 4] - t.corners[i];
      perimeter += std::sqrt(dot(d, d));
    }
    t.side_px = 0.25 * perimeter;
  }
  t.visible = t.in_front && t.inside;
  const Eigen::Vector3d centre = marker.T_C_M.translation();
  t.distance_m = centre.norm();
  const Eigen::Vector3d normal = marker.T_C_M.linear().col(2);
  if (t.distance_m > 0.0) {
    const double c = std::clamp(-normal.dot(centre) / t.distance_m, -1.0, 1.0);
    t.view_angle_rad = std::acos(c);
  }
  return t;
}

}  // namespace fidpose
