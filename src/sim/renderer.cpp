// SPDX-License-Identifier: Apache-2.0
#include "sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "sim/background_fill.hpp"
#include "sim/dot_marker.hpp"
#include "sim/supersample.hpp"

namespace fidpose {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMaxPiecesPerEdge = 1 << 14;

/// Largest normalised radius^2 up to which the radial distortion r * radial(r) increases (the model is
/// one-to-one there); +inf without radial distortion. Beyond it a radial-tangential model folds back.
double validRadius2(const PinholeRadtan& cam) {
  if (!cam.hasDistortion()) return HUGE_VAL;
  const double* d = cam.dist;
  auto rho = [d](double r) {
    const double r2 = r * r;
    return r * (1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]))) / (1 + r2 * (d[5] + r2 * (d[6] + r2 * d[7])));
  };
  constexpr double kStep = 0.005;
  double prev = 0.0;
  for (int i = 1; i <= 1000; ++i) {
    const double r = i * kStep;
    const double cur = rho(r);
    if (!(cur > prev)) return (r - kStep) * (r - kStep);
    prev = cur;
  }
  return HUGE_VAL;
}

/// Projects the edges of one planar item (plane coordinates, metres) into the rasteriser, following
/// lens distortion with short pieces.
class PlaneProjector {
 public:
  PlaneProjector(const Eigen::Isometry3d& T_C_P, const PinholeRadtan& cam, const RenderParams& params,
                 CoverageRasterizer* raster, int* segments)
      : origin_(T_C_P.translation()),
        ex_(T_C_P.linear().col(0)),
        ey_(T_C_P.linear().col(1)),
        cam_(cam),
        distorted_(cam.hasDistortion()),
        max_piece_px_(std::max(params.max_segment_px, 1e-3)),
        raster_(raster),
        segments_(segments) {}

  [[nodiscard]] Eigen::Vector3d toCamera(double x, double y) const { return origin_ + x * ex_ + y * ey_; }

  [[nodiscard]] Point2 project(double x, double y) const {
    Point2 px{};
    cam_.project(toCamera(x, y), &px);
    return px;
  }

  /// True when the plane point is in front of the camera and within the distortion model's valid range.
  [[nodiscard]] bool valid(double x, double y, double min_depth, double r2_max) const {
    const Eigen::Vector3d p = toCamera(x, y);
    if (!(p.z() >= min_depth)) return false;
    const double r2 = (p.x() * p.x() + p.y() * p.y()) / (p.z() * p.z());
    return r2 <= r2_max;
  }

  /// The directed edge a -> b of the plane, weights w0 (alpha) and w1 (premultiplied reflectance).
  void edge(double ax, double ay, double bx, double by, double w0, double w1) const {
    const Point2 pa = project(ax, ay);
    const Point2 pb = project(bx, by);
    if (!distorted_) {
      raster_->addSegment(pa, pb, w0, w1);
      ++*segments_;
      return;
    }
    const Point2 d = pb - pa;
    const double len = std::sqrt(dot(d, d));
    const int n = std::clamp(static_cast<int>(std::ceil(len / max_piece_px_)), 1, kMaxPiecesPerEdge);
    Point2 prev = pa;
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const Point2 cur = k == n ? pb : project(ax + t * (bx - ax), ay + t * (by - ay));
      raster_->addSegment(prev, cur, w0, w1);
      prev = cur;
    }
    *segments_ += n;
  }

  /// The square of half side `h` centred at the origin, counter-clockwise in the plane (x right, y up).
  void square(double h, double w0, double w1) const {
    edge(-h, h, -h, -h, w0, w1);
    edge(-h, -h, h, -h, w0, w1);
    edge(h, -h, h, h, w0, w1);
    edge(h, h, -h, h, w0, w1);
  }

  /// Orientation of a plane contour in the image: +1 when counter-clockwise plane contours have positive
  /// coverage, -1 when the plane is seen from behind.
  [[nodiscard]] double orientation(double h) const {
    const Point2 p[4] = {project(-h, h), project(-h, -h), project(h, -h), project(h, h)};
    double area = 0.0;
    for (int i = 0; i < 4; ++i) area += cross(p[i], p[(i + 1) % 4]);
    return area >= 0.0 ? 1.0 : -1.0;
  }

  /// Depth (camera z) of a plane point.
  [[nodiscard]] double depth(double x, double y) const { return toCamera(x, y).z(); }
  [[nodiscard]] double fx() const { return cam_.fx; }

 private:
  Eigen::Vector3d origin_, ex_, ey_;
  const PinholeRadtan& cam_;
  bool distorted_;
  double max_piece_px_;
  CoverageRasterizer* raster_;
  int* segments_;
};

/// A circle of radius `radius` at (cx, cy), as a counter-clockwise polygon fine enough that its chords
/// depart from the projected circle by under ~0.005 px, with the radius scaled so the polygon's area equals
/// the circle's.
void circle(const PlaneProjector& pp, double cx, double cy, double radius, double w0, double w1) {
  const double depth = std::max(pp.depth(cx, cy), 1e-9);
  const double r_px = radius * pp.fx() / depth;
  constexpr double kChordTolerancePx = 0.005;
  int n = 12;
  if (r_px > kChordTolerancePx) {
    n = static_cast<int>(std::ceil(kPi / std::acos(1.0 - kChordTolerancePx / r_px)));
  }
  n = std::clamp(n, 12, 1024);
  const double step = 2.0 * kPi / n;
  const double r = radius * std::sqrt(step / std::sin(step));
  double px = cx + r;
  double py = cy;
  for (int k = 1; k <= n; ++k) {
    const double a = k == n ? 0.0 : k * step;
    const double qx = cx + r * std::cos(a);
    const double qy = cy + r * std::sin(a);
    pp.edge(px, py, qx, qy, w0, w1);
    px = qx;
    py = qy;
  }
}

}  // namespace

Status Renderer::init(const RendererLimits& limits) {
  if (limits.max_width <= 0 || limits.max_height <= 0 || limits.max_markers < 0) {
    return Status::failure(StatusCode::kInvalidArgument, "renderer limits must be positive");
  }
  if (limits.max_supersample < 1 || limits.max_supersample > kMaxSupersample) {
    return Status::failure(StatusCode::kInvalidArgument, "renderer max_supersample must be in 1..8");
  }
  if (limits.max_exposure_subframes < 1) {
    return Status::failure(StatusCode::kInvalidArgument,
                           "renderer max_exposure_subframes must be at least 1");
  }
  limits_ = limits;
  const auto k = static_cast<std::size_t>(limits.max_supersample);
  const auto pixels =
      static_cast<std::size_t>(limits.max_width) * static_cast<std::size_t>(limits.max_height);
  raster_.init(limits.max_width * limits.max_supersample, limits.max_height * limits.max_supersample);
  const std::pair<FixedVector<float>*, std::size_t> buffers[] = {
      {&clean_, pixels},
      {&blurred_, pixels},
      {&tmp_, pixels * k},
      {&fine_, k > 1 ? pixels * k * k : 0},
      {&accum_, limits.max_exposure_subframes > 1 ? pixels * k * k : 0},
      {&noise_row_, static_cast<std::size_t>(limits.max_width)},
      {&signal_row_, static_cast<std::size_t>(limits.max_width)},
      {&col_rho2_, static_cast<std::size_t>(limits.max_width)}};
  for (const auto& [buf, size] : buffers) {
    buf->allocate(size);
    buf->resizeUninitialized(size);
    std::fill(buf->begin(), buf->end(), 0.0f);
  }
  lattice_.allocate(2 * (static_cast<std::size_t>(limits.max_width) * k + 4));
  lattice_.resizeUninitialized(lattice_.capacity());
  truth_.allocate(static_cast<std::size_t>(limits.max_markers));
  width_ = height_ = 0;
  blurred_version_ = ~0ull;
  blur_count_ = 0;
  supersample_ = 1;
  initialized_ = true;
  return Status::success();
}

void Renderer::composite() {
  float* img = target_;
  const int stride = target_stride_;
  raster_.resolve([img, stride](int x, int y, double alpha, double premult) {
    float& px = img[static_cast<std::ptrdiff_t>(y) * stride + x];
    const double a = std::clamp(alpha, 0.0, 1.0);
    px = static_cast<float>(px * (1.0 - a) + premult);
  });
}

void Renderer::drawMarker(const MarkerItem& m, const PinholeRadtan& cam, const RenderParams& p,
                          double r2_max) {
  const bool coded = m.style == MarkerStyle::kCoded;
  const Dictionary* dict = coded ? &dictionary(m.dictionary) : nullptr;
  if ((coded && (m.id < 0 || m.id >= dict->marker_count)) || (!coded && (m.id < 1 || m.id > kMaxDots)) ||
      !(m.side_m > 0.0)) {
    ++stats_.items_skipped;
    return;
  }
  const int grid = markerGridCells(m);
  const double half = 0.5 * m.side_m;
  const double cell = m.side_m / grid;
  const double quiet = std::max(m.quiet_zone_cells, 0.0) * cell;
  const double outer = half + quiet;
  PlaneProjector pp(m.T_C_M, cam, p, &raster_, &stats_.segments);
  for (int i = 0; i < 4; ++i) {
    const double sx = (i & 1) ? outer : -outer;
    const double sy = (i & 2) ? outer : -outer;
    if (!pp.valid(sx, sy, p.min_depth_m, r2_max)) {
      ++stats_.items_skipped;
      return;
    }
  }
  const double s = pp.orientation(outer);
  const double black = m.black_reflectance;
  const double white = m.white_reflectance;
  // Nested regions, each weighted by its reflectance minus the one it is cut from: the box filter of the
  // piecewise-constant marker is exact, shared edges cancel, no seams.
  if (quiet > 0.0) {
    pp.square(outer, s, s * white);
    pp.square(half, 0.0, s * (black - white));
  } else {
    pp.square(half, s, s * black);
  }
  if (coded) {
    const int n = dict->marker_size;
    const std::uint64_t code = dict->codes[m.id];
    auto whiteCell = [&](int c, int r) {  // c, r in 0..grid-1 from the printed top-left; border black
      if (c < 1 || r < 1 || c > n || r > n) return false;
      const int bit = n * n - 1 - ((r - 1) * n + (c - 1));
      return ((code >> bit) & 1u) != 0;
    };
    const double w1 = s * (white - black);
    auto gx = [&](int i) { return -half + i * cell; };
    auto gy = [&](int j) { return half - j * cell; };
    // Boundary of the white cells' union, counter-clockwise in the plane (white on the left).
    for (int j = 1; j <= n + 1; ++j) {  // horizontal grid line j between rows j-1 and j
      for (int c = 1; c <= n; ++c) {
        const bool above = whiteCell(c, j - 1);
        const bool below = whiteCell(c, j);
        if (above && !below) pp.edge(gx(c), gy(j), gx(c + 1), gy(j), 0.0, w1);
        if (below && !above) pp.edge(gx(c + 1), gy(j), gx(c), gy(j), 0.0, w1);
      }
    }
    for (int i = 1; i <= n + 1; ++i) {  // vertical grid line i between columns i-1 and i
      for (int r = 1; r <= n; ++r) {
        const bool left = whiteCell(i - 1, r);
        const bool right = whiteCell(i, r);
        if (right && !left) pp.edge(gx(i), gy(r), gx(i), gy(r + 1), 0.0, w1);
        if (left && !right) pp.edge(gx(i), gy(r + 1), gx(i), gy(r), 0.0, w1);
      }
    }
  } else {
    Point2 centres[kMaxDots];
    const int k = dotLayout(m.id, centres);
    const double radius = kDotRadius * m.side_m;
    if (m.dot_polarity == DotPolarity::kBlackDotsOnWhite) {
      pp.square(half * (1.0 - 2.0 * kDotFrameWidth), 0.0, s * (white - black));
      for (int i = 0; i < k; ++i) {
        circle(pp, centres[i].x * m.side_m, centres[i].y * m.side_m, radius, 0.0, s * (black - white));
      }
    } else {
      for (int i = 0; i < k; ++i) {
        circle(pp, centres[i].x * m.side_m, centres[i].y * m.side_m, radius, 0.0, s * (white - black));
      }
    }
  }
  composite();
  ++stats_.markers_drawn;
}

void Renderer::drawPolygon(const Scene& scene, const PolygonItem& poly, const PinholeRadtan& cam,
                           const RenderParams& p, double r2_max) {
  const auto count = static_cast<std::size_t>(std::max(poly.vertex_count, 0));
  if (poly.vertex_count < 3 || poly.first_vertex < 0 ||
      static_cast<std::size_t>(poly.first_vertex) + count > scene.polygon_vertices.size()) {
    ++stats_.items_skipped;
    return;
  }
  const Eigen::Vector2d* v = scene.polygon_vertices.data() + poly.first_vertex;
  const int n = poly.vertex_count;
  if (poly.image_space) {
    double area = 0.0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d& a = v[i];
      const Eigen::Vector2d& b = v[(i + 1) % n];
      area += a.x() * b.y() - b.x() * a.y();
    }
    const double s = area >= 0.0 ? 1.0 : -1.0;
    const int k = supersample_;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d& a = v[i];
      const Eigen::Vector2d& b = v[(i + 1) % n];
      if (k == 1) {
        raster_.addSegment({a.x(), a.y()}, {b.x(), b.y()}, s, s * poly.reflectance);
      } else {
        raster_.addSegment({toSubpixel(a.x(), k), toSubpixel(a.y(), k)},
                           {toSubpixel(b.x(), k), toSubpixel(b.y(), k)}, s, s * poly.reflectance);
      }
    }
    stats_.segments += n;
  } else {
    PlaneProjector pp(poly.T_C_P, cam, p, &raster_, &stats_.segments);
    double area = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!pp.valid(v[i].x(), v[i].y(), p.min_depth_m, r2_max)) {
        ++stats_.items_skipped;
        return;
      }
      area += cross(pp.project(v[i].x(), v[i].y()), pp.project(v[(i + 1) % n].x(), v[(i + 1) % n].y()));
    }
    const double s = area >= 0.0 ? 1.0 : -1.0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d& a = v[i];
      const Eigen::Vector2d& b = v[(i + 1) % n];
      pp.edge(a.x(), a.y(), b.x(), b.y(), s, s * poly.reflectance);
    }
  }
  composite();
  ++stats_.polygons_drawn;
}

Status Renderer::checkRender(const PinholeRadtan& camera, const RenderParams& params) const {
  if (!initialized_) return Status::failure(StatusCode::kInvalidArgument, "renderer not initialised");
  if (camera.width <= 0 || camera.height <= 0) {
    return Status::failure(StatusCode::kInvalidArgument, "camera image size must be positive");
  }
  if (camera.width > limits_.max_width || camera.height > limits_.max_height) {
    return Status::failure(StatusCode::kCapacityExceeded, "camera image larger than the renderer limits");
  }
  if (!(camera.fx > 0.0) || !(camera.fy > 0.0)) {
    return Status::failure(StatusCode::kInvalidArgument, "camera focal lengths must be positive");
  }
  if (params.supersample < 1) {
    return Status::failure(StatusCode::kInvalidArgument, "render supersample must be at least 1");
  }
  if (params.supersample > limits_.max_supersample) {
    return Status::failure(StatusCode::kCapacityExceeded, "render supersample above the renderer limits");
  }
  return Status::success();
}

void Renderer::beginClean(const PinholeRadtan& camera, int k) {
  width_ = camera.width;
  height_ = camera.height;
  supersample_ = k;
  camera_ = camera;
  ++clean_version_;
  stats_ = RenderStats{};
  truth_.clear();
  target_ = k == 1 ? clean_.data() : fine_.data();
  target_stride_ = k == 1 ? cleanStride() : fineStride();
}

void Renderer::drawScene(const Scene& scene, const PinholeRadtan& camera, const RenderParams& params,
                         bool with_truth) {
  const int k = supersample_;
  // Supersampled: everything is drawn with the camera of the k-times grid, edge pieces of the same length
  // in image pixels; the ground truth stays in the image's pixels.
  const PinholeRadtan draw_camera = k == 1 ? camera : supersampledCamera(camera, k);
  RenderParams draw_params = params;
  draw_params.max_segment_px = params.max_segment_px * k;
  raster_.setSize(draw_camera.width, draw_camera.height);
  fillBackground(scene.background, width_, height_, k, target_, target_stride_, lattice_.data());
  const double r2_max = validRadius2(camera);
  for (const PolygonItem& poly : scene.polygons) {
    if (!poly.above_markers) drawPolygon(scene, poly, draw_camera, draw_params, r2_max);
  }
  for (std::size_t i = 0; i < scene.markers.size(); ++i) {
    drawMarker(scene.markers[i], draw_camera, draw_params, r2_max);
    if (with_truth && !truth_.push(markerTruth(scene.markers[i], static_cast<int>(i), camera))) {
      ++stats_.truth_dropped;
    }
  }
  for (const PolygonItem& poly : scene.polygons) {
    if (poly.above_markers) drawPolygon(scene, poly, draw_camera, draw_params, r2_max);
  }
}

Status Renderer::renderClean(const Scene& scene, const PinholeRadtan& camera, const RenderParams& params) {
  const Status s = checkRender(camera, params);
  if (!s.ok()) return s;
  beginClean(camera, params.supersample);
  drawScene(scene, camera, params, true);
  const int k = supersample_;
  if (k > 1) boxDownsample(fine_.data(), width_, height_, k, fineStride(), clean_.data(), cleanStride());
  return Status::success();
}

Status Renderer::renderCleanExposure(const Scene* sub_scenes, int count, const PinholeRadtan& camera,
                                     const RenderParams& params, int truth_index) {
  if (!initialized_) return Status::failure(StatusCode::kInvalidArgument, "renderer not initialised");
  if (sub_scenes == nullptr) {
    return Status::failure(StatusCode::kInvalidArgument, "exposure sub_scenes must not be null");
  }
  if (count < 1) {
    return Status::failure(StatusCode::kInvalidArgument, "exposure sub-exposure count must be at least 1");
  }
  if (count > limits_.max_exposure_subframes) {
    return Status::failure(StatusCode::kCapacityExceeded,
                           "exposure sub-exposure count above RendererLimits::max_exposure_subframes");
  }
  if (truth_index < 0 || truth_index >= count) {
    return Status::failure(StatusCode::kInvalidArgument, "exposure truth_index outside 0..count-1");
  }
  if (count == 1) return renderClean(sub_scenes[0], camera, params);
  const Status s = checkRender(camera, params);
  if (!s.ok()) return s;
  beginClean(camera, params.supersample);
  const int k = supersample_;
  const int wk = width_ * k;
  const int hk = height_ * k;
  // The counters add up over the sub-exposures; truth (and truth_dropped) comes from one of them only.
  for (int i = 0; i < count; ++i) {
    drawScene(sub_scenes[i], camera, params, i == truth_index);
    for (int y = 0; y < hk; ++y) {
      const float* src = target_ + static_cast<std::ptrdiff_t>(y) * target_stride_;
      float* acc = accum_.data() + static_cast<std::ptrdiff_t>(y) * target_stride_;
      if (i == 0) {
        std::copy(src, src + wk, acc);
      } else {
        for (int x = 0; x < wk; ++x) acc[x] += src[x];
      }
    }
  }
  const float inv = 1.0f / static_cast<float>(count);
  for (int y = 0; y < hk; ++y) {
    const float* acc = accum_.data() + static_cast<std::ptrdiff_t>(y) * target_stride_;
    float* dst = target_ + static_cast<std::ptrdiff_t>(y) * target_stride_;
    for (int x = 0; x < wk; ++x) dst[x] = acc[x] * inv;
  }
  if (k > 1) boxDownsample(fine_.data(), width_, height_, k, fineStride(), clean_.data(), cleanStride());
  return Status::success();
}

Status Renderer::render(const Scene& scene, const PinholeRadtan& camera, const SensorParams& sensor,
                        std::uint64_t seed, ImageViewMut out, const RenderParams& params) {
  const Status s = renderClean(scene, camera, params);
  if (!s.ok()) return s;
  return applySensor(sensor, seed, out);
}

}  // namespace fidpose
