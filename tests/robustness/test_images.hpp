// SPDX-License-Identifier: Apache-2.0
#pragma once

// Synthetic test images for the robustness test: owned buffers with any stride, garbage in the row
// padding, and simple drawing (rectangles, polygons, checkerboards, noise, markers through a homography).
// The buffer ends exactly at the last pixel of the last row, so AddressSanitizer catches any read past it.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry2d.hpp"
#include "dict/dictionary.hpp"
#include "image/image_view.hpp"

namespace fidpose::robustness {

/// A small deterministic generator (splitmix64): the same numbers on every platform and standard library.
class Rng {
 public:
  explicit Rng(std::uint32_t seed);
  std::uint32_t next();
  /// Uniform integer in [lo, hi].
  int uniform(int lo, int hi);
  /// Uniform real in [lo, hi).
  double uniformReal(double lo, double hi);
  bool coin() { return (next() & 1u) != 0; }

 private:
  std::uint64_t state_;
};

/// How the bytes between a row's last pixel and the next row's start are filled.
enum class Padding { kZero, kWhite, kRandom, kAlternating };

/// An owned 8-bit grey image of any stride >= width.
class TestImage {
 public:
  TestImage(int width, int height, std::ptrdiff_t stride, std::uint8_t fill = 255);
  TestImage(int width, int height) : TestImage(width, height, width) {}

  [[nodiscard]] ImageView view() const { return {bytes_.data(), width_, height_, stride_}; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::ptrdiff_t stride() const { return stride_; }
  std::uint8_t& at(int x, int y) { return bytes_[static_cast<std::size_t>(y * stride_ + x)]; }
  [[nodiscard]] std::uint8_t at(int x, int y) const {
    return bytes_[static_cast<std::size_t>(y * stride_ + x)];
  }

  /// Overwrites the row padding (never the pixels).
  void fillPadding(Padding padding, Rng& rng);
  /// The same pixels with another stride and padding.
  [[nodiscard]] TestImage restrided(std::ptrdiff_t stride, Padding padding, Rng& rng) const;

  void fill(std::uint8_t value);
  /// Pixels with x0 <= x < x1, y0 <= y < y1 (clipped to the image).
  void fillRect(int x0, int y0, int x1, int y1, std::uint8_t value);
  /// Pixels whose centre lies inside the polygon (even-odd rule; any simple or self-crossing polygon).
  void fillPolygon(const std::vector<Point2>& polygon, std::uint8_t value);
  void fillDisc(Point2 centre, double radius, std::uint8_t value);
  /// Squares of `cell` pixels alternating between `dark` and `bright`, starting at (offset_x, offset_y).
  void checkerboard(int cell, int offset_x, int offset_y, std::uint8_t dark = 0, std::uint8_t bright = 255);
  /// Uniform noise in [lo, hi].
  void noise(Rng& rng, int lo = 0, int hi = 255);
  /// Adds Gaussian-like noise (sum of uniforms) of roughly `sigma` grey levels, clamped.
  void addNoise(Rng& rng, double sigma);
  /// A 3x3 box blur (repeated `passes` times).
  void boxBlur(int passes);
  /// A linear ramp from `a` at the left/top to `b` at the right/bottom.
  void gradient(std::uint8_t a, std::uint8_t b, bool horizontal);

  /// A coded marker (black border of one cell, interior cells from `code`, 1 = white, MSB = top-left)
  /// mapped onto the quadrilateral `quad` (the marker's printed top-left, top-right, bottom-right,
  /// bottom-left), with a white quiet zone of `quiet` cells around it.
  void drawCodedMarker(const Point2 quad[4], std::uint64_t code, int marker_size, double quiet = 1.0);
  /// A dot marker: a black square holding `dots` white discs, or (inverted) a black frame with a white
  /// interior holding black discs.
  void drawDotMarker(const Point2 quad[4], int dots, bool inverted, Rng& rng);

 private:
  std::vector<std::uint8_t> bytes_;
  int width_;
  int height_;
  std::ptrdiff_t stride_;
};

/// An axis-aligned square quad of side `side` px with its top-left at (x, y), turned by `angle` radians
/// about its centre.
void squareQuad(double x, double y, double side, double angle, Point2 quad[4]);
/// A random convex-ish quad (a square with jittered corners) of about `side` px around `centre`.
void randomQuad(Rng& rng, Point2 centre, double side, Point2 quad[4]);

}  // namespace fidpose::robustness
