// SPDX-License-Identifier: Apache-2.0
#include "test_images.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace fidpose::robustness {

Rng::Rng(std::uint32_t seed) : state_(0x9E3779B97F4A7C15ull * (seed + 1u)) {}

std::uint32_t Rng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::uint32_t>((z ^ (z >> 31)) >> 32);
}

int Rng::uniform(int lo, int hi) {
  const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
  return static_cast<int>(lo + static_cast<std::int64_t>(next() % span));
}

double Rng::uniformReal(double lo, double hi) { return lo + (hi - lo) * (next() / 4294967296.0); }

TestImage::TestImage(int width, int height, std::ptrdiff_t stride, std::uint8_t fill_value)
    : bytes_(static_cast<std::size_t>((height - 1) * stride + width), fill_value),
      width_(width),
      height_(height),
      stride_(stride) {}

void TestImage::fillPadding(Padding padding, Rng& rng) {
  for (int y = 0; y + 1 < height_; ++y) {
    for (std::ptrdiff_t i = width_; i < stride_; ++i) {
      std::uint8_t v = 0;
      switch (padding) {
        case Padding::kZero: v = 0; break;
        case Padding::kWhite: v = 255; break;
        case Padding::kRandom: v = static_cast<std::uint8_t>(rng.next()); break;
        case Padding::kAlternating: v = ((i + y) & 1) ? 255 : 0; break;
      }
      bytes_[static_cast<std::size_t>(y * stride_ + i)] = v;
    }
  }
}

TestImage TestImage::restrided(std::ptrdiff_t stride, Padding padding, Rng& rng) const {
  TestImage out(width_, height_, stride);
  out.fillPadding(padding, rng);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) out.at(x, y) = at(x, y);
  return out;
}

void TestImage::fill(std::uint8_t value) { fillRect(0, 0, width_, height_, value); }

void TestImage::fillRect(int x0, int y0, int x1, int y1, std::uint8_t value) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_);
  y1 = std::min(y1, height_);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) at(x, y) = value;
}

void TestImage::fillPolygon(const std::vector<Point2>& polygon, std::uint8_t value) {
  if (polygon.size() < 3) return;
  double min_x = polygon[0].x, max_x = min_x, min_y = polygon[0].y, max_y = min_y;
  for (const Point2& p : polygon) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(min_x)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(max_x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(min_y)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(max_y)));
  const std::size_t n = polygon.size();
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      bool inside = false;
      for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Point2& a = polygon[i];
        const Point2& b = polygon[j];
        if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) inside = !inside;
      }
      if (inside) at(x, y) = value;
    }
  }
}

void TestImage::fillDisc(Point2 centre, double radius, std::uint8_t value) {
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x - radius)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(centre.x + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y - radius)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(centre.y + radius)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y) <= radius * radius)
        at(x, y) = value;
}

void TestImage::checkerboard(int cell, int offset_x, int offset_y, std::uint8_t dark, std::uint8_t bright) {
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const int cx = (x + offset_x) / cell;
      const int cy = (y + offset_y) / cell;
      at(x, y) = ((cx + cy) & 1) ? bright : dark;
    }
  }
}

void TestImage::noise(Rng& rng, int lo, int hi) {
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) at(x, y) = static_cast<std::uint8_t>(rng.uniform(lo, hi));
}

void TestImage::addNoise(Rng& rng, double sigma) {
  // The sum of 4 uniforms in [-1, 1) has variance 4/3.
  const double scale = sigma / std::sqrt(4.0 / 3.0);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += rng.uniformReal(-1.0, 1.0);
      const double v = std::clamp(at(x, y) + scale * s, 0.0, 255.0);
      at(x, y) = static_cast<std::uint8_t>(std::lround(v));
    }
  }
}

void TestImage::boxBlur(int passes) {
  std::vector<std::uint8_t> copy(static_cast<std::size_t>(width_) * height_);
  for (int p = 0; p < passes; ++p) {
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) copy[static_cast<std::size_t>(y) * width_ + x] = at(x, y);
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        int sum = 0;
        int count = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx;
            const int yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= width_ || yy >= height_) continue;
            sum += copy[static_cast<std::size_t>(yy) * width_ + xx];
            ++count;
          }
        }
        at(x, y) = static_cast<std::uint8_t>((sum + count / 2) / count);
      }
    }
  }
}

void TestImage::gradient(std::uint8_t a, std::uint8_t b, bool horizontal) {
  const int n = horizontal ? width_ : height_;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const double t = n > 1 ? (horizontal ? x : y) / double(n - 1) : 0.0;
      at(x, y) = static_cast<std::uint8_t>(std::lround(a + t * (b - a)));
    }
  }
}

namespace {

// The homography H with H * (u, v, 1) ~ (x, y, 1) mapping the unit square's corners (0,0), (1,0), (1,1),
// (0,1) to quad[0..3].
Eigen::Matrix3d unitSquareToQuad(const Point2 quad[4]) {
  const double u[4] = {0, 1, 1, 0};
  const double v[4] = {0, 0, 1, 1};
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const double x = quad[i].x;
    const double y = quad[i].y;
    a.row(2 * i) << u[i], v[i], 1, 0, 0, 0, -u[i] * x, -v[i] * x;
    a.row(2 * i + 1) << 0, 0, 0, u[i], v[i], 1, -u[i] * y, -v[i] * y;
    b(2 * i) = x;
    b(2 * i + 1) = y;
  }
  const Eigen::Matrix<double, 8, 1> h = a.fullPivLu().solve(b);
  Eigen::Matrix3d m;
  m << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return m;
}

// Calls paint(u, v) for every pixel whose centre maps into [lo, hi]^2 of the marker's unit square, with
// the pixel's marker coordinates; paint returns the grey value or -1 to leave the pixel alone.
template <typename Paint>
void paintQuad(TestImage& img, const Point2 quad[4], double lo, double hi, Paint paint) {
  const Eigen::Matrix3d h = unitSquareToQuad(quad);
  const Eigen::Matrix3d inv = h.inverse();
  if (!inv.allFinite()) return;
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  const double us[4] = {lo, hi, hi, lo};
  const double vs[4] = {lo, lo, hi, hi};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = h * Eigen::Vector3d(us[i], vs[i], 1.0);
    if (p.z() <= 1e-12) return;  // the quiet zone crosses the horizon: skip such a draw
    min_x = std::min(min_x, p.x() / p.z());
    max_x = std::max(max_x, p.x() / p.z());
    min_y = std::min(min_y, p.y() / p.z());
    max_y = std::max(max_y, p.y() / p.z());
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(std::max(min_x, -1.0))));
  const int x1 = std::min(img.width() - 1, static_cast<int>(std::ceil(std::min(max_x, 1e7))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::max(min_y, -1.0))));
  const int y1 = std::min(img.height() - 1, static_cast<int>(std::ceil(std::min(max_y, 1e7))));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector3d q = inv * Eigen::Vector3d(x, y, 1.0);
      if (q.z() <= 0.0) continue;
      const double u = q.x() / q.z();
      const double v = q.y() / q.z();
      if (u < lo || u >= hi || v < lo || v >= hi) continue;
      const int value = paint(u, v);
      if (value >= 0) img.at(x, y) = static_cast<std::uint8_t>(value);
    }
  }
}

}  // namespace

void TestImage::drawCodedMarker(const Point2 quad[4], std::uint64_t code, int marker_size, double quiet) {
  const int cells = marker_size + 2;
  const double q = quiet / cells;
  paintQuad(*this, quad, -q, 1.0 + q, [&](double u, double v) {
    if (u < 0.0 || v < 0.0 || u >= 1.0 || v >= 1.0) return 255;
    const int col = std::min(cells - 1, static_cast<int>(u * cells));
    const int row = std::min(cells - 1, static_cast<int>(v * cells));
    if (col == 0 || row == 0 || col == cells - 1 || row == cells - 1) return 0;
    const int bit = (row - 1) * marker_size + (col - 1);
    const int shift = marker_size * marker_size - 1 - bit;
    return ((code >> shift) & 1u) ? 255 : 0;
  });
}

void TestImage::drawDotMarker(const Point2 quad[4], int dots, bool inverted, Rng& rng) {
  // Dots on a 3x3 grid of the interior, in a random order, so counts up to 9 fit without overlap.
  int slots[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  for (int i = 8; i > 0; --i) std::swap(slots[i], slots[rng.uniform(0, i)]);
  const int k = std::clamp(dots, 0, 9);
  const double frame = 0.15;
  const double radius = 0.07;
  paintQuad(*this, quad, -0.15, 1.15, [&](double u, double v) {
    if (u < 0.0 || v < 0.0 || u >= 1.0 || v >= 1.0) return 255;
    const bool in_frame = u < frame || v < frame || u >= 1.0 - frame || v >= 1.0 - frame;
    if (in_frame) return 0;
    for (int i = 0; i < k; ++i) {
      const double cu = frame + (0.5 + slots[i] % 3) * (1.0 - 2 * frame) / 3.0;
      const double cv = frame + (0.5 + slots[i] / 3) * (1.0 - 2 * frame) / 3.0;
      if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= radius * radius) return inverted ? 0 : 255;
    }
    return inverted ? 255 : 0;
  });
}

void squareQuad(double x, double y, double side, double angle, Point2 quad[4]) {
  const double cx = x + side / 2.0;
  const double cy = y + side / 2.0;
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double du[4] = {-0.5, 0.5, 0.5, -0.5};
  const double dv[4] = {-0.5, -0.5, 0.5, 0.5};
  for (int i = 0; i < 4; ++i) {
    const double px = du[i] * side;
    const double py = dv[i] * side;
    quad[i] = {cx + c * px - s * py, cy + s * px + c * py};
  }
}

void randomQuad(Rng& rng, Point2 centre, double side, Point2 quad[4]) {
  squareQuad(centre.x - side / 2.0, centre.y - side / 2.0, side, rng.uniformReal(0.0, 6.283185307179586),
             quad);
  const double jitter = 0.15 * side;
  for (int i = 0; i < 4; ++i) {
    quad[i].x += rng.uniformReal(-jitter, jitter);
    quad[i].y += rng.uniformReal(-jitter, jitter);
  }
}

}  // namespace fidpose::robustness
