// SPDX-License-Identifier: Apache-2.0
#include "dots/dot_layout.hpp"

namespace fidpose {
namespace {

// Bit (row * 3 + col), row 0 = top.
constexpr unsigned bit(int row, int col) { return 1u << (row * 3 + col); }
constexpr unsigned kTL = bit(0, 0), kTM = bit(0, 1), kTR = bit(0, 2);
constexpr unsigned kML = bit(1, 0), kC = bit(1, 1), kMR = bit(1, 2);
constexpr unsigned kBL = bit(2, 0), kBM = bit(2, 1), kBR = bit(2, 2);
constexpr unsigned kFaces[kMaxDots] = {
    kC,
    kTL | kBR,
    kTL | kC | kBR,
    kTL | kTR | kBL | kBR,
    kTL | kTR | kC | kBL | kBR,
    kTL | kML | kBL | kTR | kMR | kBR,
    kTL | kML | kBL | kC | kTR | kMR | kBR,
    kTL | kTM | kTR | kML | kMR | kBL | kBM | kBR,
    kTL | kTM | kTR | kML | kC | kMR | kBL | kBM | kBR,
};

}  // namespace

unsigned dotLayoutMask(int k) { return (k >= 1 && k <= kMaxDots) ? kFaces[k - 1] : 0u; }

int dotLayout(int k, Point2* centres) {
  const unsigned mask = dotLayoutMask(k);
  if (mask == 0) return 0;
  int n = 0;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      if (mask & bit(row, col)) centres[n++] = {kDotPitch * (col - 1), kDotPitch * (1 - row)};
    }
  }
  return n;
}

unsigned rotateDotMask(unsigned mask) {
  // (row, col) -> (col, 2 - row): a quarter turn clockwise on the page.
  unsigned out = 0;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      if (mask & bit(row, col)) out |= bit(col, 2 - row);
    }
  }
  return out;
}

}  // namespace fidpose
