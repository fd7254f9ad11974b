// SPDX-License-Identifier: Apache-2.0
#include "sim/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/dot_marker.hpp"
#include "sim/marker_truth.hpp"
#include "sim/rng.hpp"

namespace fidpose {

namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

/// A pose whose plane faces the camera at pixel `centre` and depth `z` (camera z, metres), then tilted by
/// `tilt` about a random in-plane axis and turned by a random angle about its own normal.
Eigen::Isometry3d samplePlanePose(const PinholeRadtan& cam, Point2 centre, double z, double tilt, Rng& rng) {
  Eigen::Vector3d ray;
  cam.unproject(centre, &ray);
  const Eigen::Vector3d position = ray * (z / ray.z());
  // Facing frame: z toward the camera, y roughly up in the image (camera -y).
  const Eigen::Vector3d zf = -ray;
  const Eigen::Vector3d up(0, -1, 0);
  const Eigen::Vector3d yf = (up - zf.dot(up) * zf).normalized();
  const Eigen::Vector3d xf = yf.cross(zf);
  Eigen::Matrix3d facing;
  facing << xf, yf, zf;
  const double axis_angle = rng.uniform(0.0, 2.0 * kPi);
  const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
  const double spin = rng.uniform(0.0, 2.0 * kPi);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = facing * Eigen::AngleAxisd(tilt, axis).toRotationMatrix() *
               Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = position;
  return T;
}

namespace {

struct Quad {
  Point2 p[4];
};

/// True when convex quads a and b are at least `gap` apart (separating-axis test over their edge normals).
bool separated(const Quad& a, const Quad& b, double gap) {
  for (const Quad* q : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const Point2 e = q->p[(i + 1) % 4] - q->p[i];
      const double len = std::sqrt(dot(e, e));
      if (len <= 0.0) continue;
      const Point2 nrm{-e.y / len, e.x / len};
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (int k = 0; k < 4; ++k) {
        amin = std::min(amin, dot(nrm, a.p[k]));
        amax = std::max(amax, dot(nrm, a.p[k]));
        bmin = std::min(bmin, dot(nrm, b.p[k]));
        bmax = std::max(bmax, dot(nrm, b.p[k]));
      }
      if (amax + gap <= bmin || bmax + gap <= amin) return true;
    }
  }
  return false;
}

/// Projects the quiet-zone square of `m` (8 points per side); false when any point is behind the camera
/// or closer than `margin` to the image border. Fills the 4 outer corners.
bool quietZoneInside(const MarkerItem& m, const PinholeRadtan& cam, double margin, Quad* quad) {
  const double h = 0.5 * m.side_m * (1.0 + 2.0 * m.quiet_zone_cells / markerGridCells(m));
  static constexpr double kSx[4] = {-1, 1, 1, -1};
  static constexpr double kSy[4] = {1, 1, -1, -1};
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    for (int k = 0; k < 8; ++k) {
      const double t = k / 8.0;
      const double x = h * (kSx[i] + t * (kSx[j] - kSx[i]));
      const double y = h * (kSy[i] + t * (kSy[j] - kSy[i]));
      Point2 px;
      if (!cam.project(m.T_C_M * Eigen::Vector3d(x, y, 0.0), &px)) return false;
      if (px.x < margin || px.y < margin || px.x > cam.width - 1 - margin || px.y > cam.height - 1 - margin) {
        return false;
      }
      if (k == 0) quad->p[i] = px;
    }
  }
  return true;
}

}  // namespace

int buildRandomMarkerScene(const RandomMarkerSceneParams& params, const PinholeRadtan& camera,
                           std::uint64_t seed, Scene* scene) {
  scene->clear();
  scene->background = params.background;
  if (params.count <= 0 || camera.width <= 0 || camera.height <= 0 || !(params.side_px_min > 0.0)) return 0;
  Rng rng(seed);
  const bool coded = params.style == MarkerStyle::kCoded;
  const Dictionary& dict = dictionary(params.dictionary);
  const double log_min = std::log(params.side_px_min);
  const double log_max = std::log(std::max(params.side_px_max, params.side_px_min));
  // Quads of placed markers; the scene's own vector would need a second allocation, so recompute them.
  auto quadOf = [&](const MarkerItem& m) {
    Quad q{};
    quietZoneInside(m, camera, -1e9, &q);
    return q;
  };
  int placed = 0;
  for (int n = 0; n < params.count; ++n) {
    MarkerItem m;
    m.style = params.style;
    m.dictionary = params.dictionary;
    m.side_m = params.side_m;
    m.quiet_zone_cells = params.quiet_zone_cells;
    m.dot_polarity = params.dot_polarity;
    if (coded) {
      if (placed >= dict.marker_count) break;
      bool unique = false;
      while (!unique) {
        m.id = static_cast<int>(rng.below(static_cast<std::uint32_t>(dict.marker_count)));
        unique = std::none_of(scene->markers.begin(), scene->markers.end(),
                              [&](const MarkerItem& o) { return o.id == m.id; });
      }
    } else {
      m.id = 1 + static_cast<int>(rng.below(kMaxDots));
    }
    for (int attempt = 0; attempt < params.max_attempts; ++attempt) {
      const double side_px = std::exp(rng.uniform(log_min, log_max));
      const double extent =
          side_px * (1.0 + 2.0 * params.quiet_zone_cells / markerGridCells(m)) * 0.5 * std::sqrt(2.0);
      const double lo_x = extent + params.margin_px, hi_x = camera.width - 1 - extent - params.margin_px;
      const double lo_y = extent + params.margin_px, hi_y = camera.height - 1 - extent - params.margin_px;
      if (lo_x >= hi_x || lo_y >= hi_y) continue;
      const Point2 centre{rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y)};
      const double z = camera.fx * params.side_m / side_px;
      const double tilt = rng.uniform(0.0, std::max(params.max_tilt_rad, 0.0));
      m.T_C_M = samplePlanePose(camera, centre, z, tilt, rng);
      Quad q{};
      if (!quietZoneInside(m, camera, params.margin_px, &q)) continue;
      const bool clear = std::all_of(scene->markers.begin(), scene->markers.end(), [&](const MarkerItem& o) {
        return separated(q, quadOf(o), params.margin_px);
      });
      if (!clear) continue;
      scene->markers.push_back(m);
      ++placed;
      break;
    }
  }
  return placed;
}

}  // namespace fidpose
