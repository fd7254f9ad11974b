// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/rng.hpp"
#include "sim/scene_builder.hpp"

namespace fidpose {

namespace {

constexpr double kPi = std::numbers::pi;

/// Appends a polygon with the given plane-frame vertices.
void addPolygon(Scene* scene, const Eigen::Isometry3d& T_C_P, const Eigen::Vector2d* v, int n, double refl) {
  PolygonItem p;
  p.T_C_P = T_C_P;
  p.first_vertex = static_cast<int>(scene->polygon_vertices.size());
  p.vertex_count = n;
  p.reflectance = refl;
  for (int i = 0; i < n; ++i) scene->polygon_vertices.push_back(v[i]);
  scene->polygons.push_back(p);
}

/// Vertices of a random shape of about unit size (centred at 0): square, rectangle, triangle, convex
/// polygon or star. Returns the count (<= 16).
int randomShape(Rng& rng, Eigen::Vector2d* v) {
  switch (rng.below(5)) {
    case 0: v[0] = {-0.5, -0.5}, v[1] = {0.5, -0.5}, v[2] = {0.5, 0.5}, v[3] = {-0.5, 0.5}; return 4;
    case 1: {
      const double a = rng.uniform(0.15, 0.5);
      v[0] = {-0.5, -a}, v[1] = {0.5, -a}, v[2] = {0.5, a}, v[3] = {-0.5, a};
      return 4;
    }
    case 2:
      for (int i = 0; i < 3; ++i) v[i] = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
      return 3;
    case 3: {
      const int n = 5 + static_cast<int>(rng.below(4));
      double angles[16];  // n <= 8; sized for the sort's insertion threshold (a GCC -Warray-bounds false
                          // positive)
      for (int i = 0; i < n; ++i) angles[i] = rng.uniform(0.0, 2.0 * kPi);
      std::sort(angles, angles + n);
      for (int i = 0; i < n; ++i) v[i] = 0.5 * Eigen::Vector2d(std::cos(angles[i]), std::sin(angles[i]));
      return n;
    }
    default: {
      const int points = 4 + static_cast<int>(rng.below(5));
      const double inner = rng.uniform(0.15, 0.35);
      for (int i = 0; i < 2 * points; ++i) {
        const double a = kPi * i / points;
        const double r = (i % 2 == 0) ? 0.5 : inner;
        v[i] = r * Eigen::Vector2d(std::cos(a), std::sin(a));
      }
      return 2 * points;
    }
  }
}

}  // namespace

int buildClutterScene(const ClutterSceneParams& params, const PinholeRadtan& camera, std::uint64_t seed,
                      Scene* scene) {
  scene->clear();
  Rng rng(seed);
  Background& bg = scene->background;
  bg = Background{};
  bg.seed = rng.next();
  switch (rng.below(4)) {
    case 0:
      bg.kind = BackgroundKind::kUniform;
      bg.a = rng.uniform(0.05, 0.95);
      break;
    case 1:
      bg.kind = BackgroundKind::kLinearGradient;
      bg.a = rng.uniform(0.3, 0.7);
      bg.angle_rad = rng.uniform(0.0, 2.0 * kPi);
      bg.slope_per_px = rng.uniform(-0.6, 0.6) / std::max(camera.width, camera.height);
      break;
    case 2:
      bg.kind = BackgroundKind::kValueNoise;
      bg.a = rng.uniform(0.3, 0.7);
      bg.b = rng.uniform(0.1, 0.45);
      bg.cell_px = rng.uniform(12.0, 128.0);
      bg.octaves = 1 + static_cast<int>(rng.below(4));
      break;
    default:
      bg.kind = BackgroundKind::kCheckerboard;
      bg.a = rng.uniform(0.0, 1.0);
      bg.b = rng.uniform(0.0, 1.0);
      bg.cell_px = rng.uniform(6.0, 64.0);
      bg.offset_px[0] = rng.uniform(0.0, 64.0);
      bg.offset_px[1] = rng.uniform(0.0, 64.0);
      break;
  }
  const double log_min = std::log(std::max(params.min_size_px, 1.0));
  const double log_max = std::log(std::max(params.max_size_px, params.min_size_px));
  constexpr double kNominalSizeM = 0.1;
  auto pose = [&](double size_px) {
    const Point2 centre{rng.uniform(-0.1, 1.1) * camera.width, rng.uniform(-0.1, 1.1) * camera.height};
    const double z = camera.fx * kNominalSizeM / size_px;
    return samplePlanePose(camera, centre, z, rng.uniform(0.0, std::max(params.max_tilt_rad, 0.0)), rng);
  };
  Eigen::Vector2d v[16];
  for (int i = 0; i < params.shapes; ++i) {
    const double size_px = std::exp(rng.uniform(log_min, log_max));
    const Eigen::Isometry3d T = pose(size_px);
    const int n = randomShape(rng, v);
    for (int k = 0; k < n; ++k) v[k] *= kNominalSizeM;
    addPolygon(scene, T, v, n, rng.uniform(0.0, 1.0));
  }
  // Drawn last so no other shape lands inside them: black squares with elongated white slivers (not
  // round, not on a cell grid), and black frames with an empty interior.
  for (int i = 0; i < params.black_squares; ++i) {
    const double size_px = std::exp(rng.uniform(log_min, log_max));
    const Eigen::Isometry3d T = pose(size_px);
    const double h = 0.5 * kNominalSizeM;
    v[0] = {-h, -h}, v[1] = {h, -h}, v[2] = {h, h}, v[3] = {-h, h};
    addPolygon(scene, T, v, 4, rng.uniform(0.0, 0.15));
    const int blobs = 1 + static_cast<int>(rng.below(5));
    for (int b = 0; b < blobs; ++b) {
      const Eigen::Vector2d c(rng.uniform(-0.5, 0.5) * h, rng.uniform(-0.5, 0.5) * h);
      const double a = rng.uniform(0.0, kPi);
      const Eigen::Vector2d along(std::cos(a), std::sin(a));
      const Eigen::Vector2d across(-along.y(), along.x());
      const double len = rng.uniform(0.3, 0.9) * h;
      const double wid = len * rng.uniform(0.08, 0.3);
      v[0] = c - len * along - wid * across;
      v[1] = c + len * along;
      v[2] = c - len * along + wid * across;
      addPolygon(scene, T, v, 3, rng.uniform(0.8, 1.0));
    }
  }
  for (int i = 0; i < params.frames; ++i) {
    const double size_px = std::exp(rng.uniform(log_min, log_max));
    const Eigen::Isometry3d T = pose(size_px);
    const double h = 0.5 * kNominalSizeM;
    const double inner = h * rng.uniform(0.5, 0.85);
    v[0] = {-h, -h}, v[1] = {h, -h}, v[2] = {h, h}, v[3] = {-h, h};
    addPolygon(scene, T, v, 4, rng.uniform(0.0, 0.15));
    v[0] = {-inner, -inner}, v[1] = {inner, -inner}, v[2] = {inner, inner}, v[3] = {-inner, inner};
    addPolygon(scene, T, v, 4, rng.uniform(0.8, 1.0));
  }
  return static_cast<int>(scene->polygons.size());
}

}  // namespace fidpose
