// SPDX-License-Identifier: Apache-2.0
#include "scenes.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dict/dictionary.hpp"

namespace fidpose::robustness {

namespace {

Point2 randomPoint(Rng& rng, int w, int h, double slack) {
  return {rng.uniformReal(-slack, w + slack), rng.uniformReal(-slack, h + slack)};
}

std::uint8_t randomGrey(Rng& rng) { return static_cast<std::uint8_t>(rng.uniform(0, 255)); }

void randomBackground(Rng& rng, TestImage& img, std::string& name) {
  switch (rng.uniform(0, 4)) {
    case 0:
      img.fill(255);
      name += "white";
      break;
    case 1:
      img.fill(0);
      name += "black";
      break;
    case 2:
      img.fill(randomGrey(rng));
      name += "grey";
      break;
    case 3:
      img.gradient(randomGrey(rng), randomGrey(rng), rng.coin());
      name += "gradient";
      break;
    default:
      img.noise(rng, rng.uniform(0, 128), rng.uniform(128, 255));
      name += "noise";
      break;
  }
}

void finish(Rng& rng, TestImage& img, std::string& name) {
  if (rng.uniform(0, 3) == 0) {
    img.boxBlur(rng.uniform(1, 2));
    name += "+blur";
  }
  if (rng.uniform(0, 2) == 0) {
    const double sigma = rng.uniformReal(0.5, 12.0);
    img.addNoise(rng, sigma);
    name += "+noise";
  }
}

}  // namespace

TestImage randomClutter(Rng& rng, int w, int h, std::ptrdiff_t stride, std::string& name) {
  TestImage img(w, h, stride > 0 ? stride : w);
  name = std::to_string(w) + "x" + std::to_string(h) + " clutter ";
  randomBackground(rng, img, name);
  const int shapes = rng.uniform(0, 40);
  for (int i = 0; i < shapes; ++i) {
    const std::uint8_t value = rng.coin() ? static_cast<std::uint8_t>(rng.coin() ? 0 : 255) : randomGrey(rng);
    switch (rng.uniform(0, 5)) {
      case 0: {  // rectangle, also degenerate (one pixel wide) and partly outside
        const int x0 = rng.uniform(-w / 4, w);
        const int y0 = rng.uniform(-h / 4, h);
        img.fillRect(x0, y0, x0 + rng.uniform(1, std::max(1, w / 2)), y0 + rng.uniform(1, std::max(1, h / 2)),
                     value);
        break;
      }
      case 1: {  // polygon of 3..9 random vertices, self-crossing ones included
        std::vector<Point2> poly(static_cast<std::size_t>(rng.uniform(3, 9)));
        for (Point2& p : poly) p = randomPoint(rng, w, h, 0.2 * w);
        img.fillPolygon(poly, value);
        break;
      }
      case 2: {  // a near-square quad: the shape most likely to reach the decoder
        Point2 quad[4];
        randomQuad(rng, randomPoint(rng, w, h, 0.0),
                   rng.uniformReal(2.0, std::max(3.0, 0.8 * std::min(w, h))), quad);
        img.fillPolygon({quad[0], quad[1], quad[2], quad[3]}, value);
        break;
      }
      case 3:
        img.fillDisc(randomPoint(rng, w, h, 0.0), rng.uniformReal(0.5, 0.3 * std::max(w, h)), value);
        break;
      case 4: {  // thin lines (one-pixel contours)
        const int x = rng.uniform(0, w - 1);
        if (rng.coin())
          img.fillRect(x, 0, x + 1, h, value);
        else
          img.fillRect(0, rng.uniform(0, h - 1), w, rng.uniform(0, h), value);
        break;
      }
      default:  // salt and pepper
        for (int k = rng.uniform(1, std::max(1, w * h / 8)); k > 0; --k) {
          img.at(rng.uniform(0, w - 1), rng.uniform(0, h - 1)) = rng.coin() ? 0 : 255;
        }
        break;
    }
  }
  name += " " + std::to_string(shapes) + " shapes";
  finish(rng, img, name);
  return img;
}

TestImage randomMarkers(Rng& rng, int w, int h, std::ptrdiff_t stride, int max_markers, int max_side,
                        std::string& name) {
  TestImage img(w, h, stride > 0 ? stride : w);
  name = std::to_string(w) + "x" + std::to_string(h) + " markers ";
  if (rng.uniform(0, 2) == 0) {
    randomBackground(rng, img, name);
  } else {
    img.fill(static_cast<std::uint8_t>(rng.uniform(200, 255)));
    name += "light";
  }
  const int count = rng.uniform(1, std::max(1, max_markers));
  for (int i = 0; i < count; ++i) {
    Point2 quad[4];
    const double side = rng.uniformReal(3.0, std::max(4.0, static_cast<double>(max_side)));
    // Mostly inside, some across the edge.
    const double slack = rng.uniform(0, 4) == 0 ? side / 2 : -side / 2;
    const Point2 centre = {rng.uniformReal(-slack, w + slack), rng.uniformReal(-slack, h + slack)};
    if (rng.uniform(0, 2) == 0) {
      squareQuad(centre.x - side / 2, centre.y - side / 2, side, rng.coin() ? 0.0 : rng.uniformReal(0.0, 6.3),
                 quad);
    } else {
      randomQuad(rng, centre, side, quad);
    }
    const int kind = rng.uniform(0, 3);
    if (kind <= 1) {  // a real code of a random dictionary, or random bits of its size
      const auto id = static_cast<DictionaryId>(rng.uniform(0, kDictionaryCount - 1));
      const Dictionary& dict = dictionary(id);
      std::uint64_t code = 0;
      if (kind == 0 && dict.marker_count > 0) {
        code = dict.codes[rng.uniform(0, dict.marker_count - 1)];
      } else {
        code = (static_cast<std::uint64_t>(rng.next()) << 32) | rng.next();
      }
      img.drawCodedMarker(quad, code, dict.marker_size, rng.uniform(0, 4) == 0 ? 0.0 : 1.0);
    } else {
      img.drawDotMarker(quad, rng.uniform(0, 12), rng.coin(), rng);
    }
  }
  name += " " + std::to_string(count);
  finish(rng, img, name);
  return img;
}

TestImage markerGrid(DictionaryId dict_id, int cols, int rows, int side, int gap) {
  const Dictionary& dict = dictionary(dict_id);
  TestImage img(cols * (side + gap) + gap, rows * (side + gap) + gap);
  int id = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c, ++id) {
      Point2 quad[4];
      squareQuad(gap + c * (side + gap), gap + r * (side + gap), side, 0.0, quad);
      img.drawCodedMarker(quad, dict.codes[id % dict.marker_count], dict.marker_size, 0.0);
    }
  }
  return img;
}

}  // namespace fidpose::robustness
