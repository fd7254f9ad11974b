// SPDX-License-Identifier: Apache-2.0
#include "detect/corner_refine.hpp"

#include <algorithm>
#include <cmath>

#include "detect/edge_intersection.hpp"
#include "detect/edge_refine.hpp"
#include "detect/homography.hpp"
#include "detect/side_frame.hpp"
#include "dict/dictionary.hpp"

namespace fidpose {
namespace {

// A side's fit is suspect when its RMS residual exceeds kResidualOutlier times the median of the
// marker's sides (the image's noise and compression are alike along the four sides; a band that reached
// past a narrow quiet zone or into a neighbour is not), or kMaxResidualFrac of the edge's contrast.
constexpr double kResidualOutlier = 3.0;
constexpr double kReplaceShiftPx = 0.5;
constexpr double kMaxResidualFrac = 0.3;

bool suspect(const EdgeLine& line, double typical) {
  return line.residual_grey > kMaxResidualFrac * line.contrast_grey ||
         (typical > 0.0 && line.residual_grey > kResidualOutlier * typical);
}

double length(Point2 v) { return std::sqrt(dot(v, v)); }

// Sine of the interior angle at corner c of a quad.
double cornerSine(const Point2 q[4], int c) {
  const Point2 a = q[(c + 3) % 4] - q[c];
  const Point2 b = q[(c + 1) % 4] - q[c];
  const double la = length(a), lb = length(b);
  if (la < 1e-9 || lb < 1e-9) return 0.0;
  return std::fabs(cross(a, b)) / (la * lb);
}

// The edge spread assumed before a side has been fitted (a sharp camera: a 0.6 px Gaussian PSF with the
// pixel's box), and how many spreads away the next edge must stay for a fit to be unbiased: the band is
// held that far from the inner edge of the black border (the marker's first cells, a bright one blurring
// into the border) and from the outer edge of a one-cell quiet zone. With less room, a blurred neighbour
// step of a few per cent of the contrast in the band's last pixels shifts the fitted line by a sizeable
// fraction of its own uncertainty, the same way on every side: the marker looks larger, the pose nearer.
constexpr double kAssumedSpreadPx = 0.7;
constexpr double kClearanceSpreads = 2.5;
// A short band's fit whose offset variance is inflated beyond kMaxOffsetInflation by the other parameters
// (1-15 for well-posed fits, thousands when the plateaus are not seen) is checked against the wider band's,
// and kept while its offset variance is within kNarrowVarianceRatio of that one's (about the ratio of
// their pixel counts and plateau coverage for a well-posed fit).
constexpr double kMaxOffsetInflation = 20.0;
constexpr double kNarrowVarianceRatio = 4.0;
// Cells per side of the largest grid (an 8 x 8 code with its border).
constexpr int kMaxGrid = 10;

// The cells next to the border along side i (clockwise from the printed top, a -> b = corner i -> i + 1)
// of a printed grid (markerCells' layout), in the order along the side, the border's corner cells included.
void innerRow(const std::uint8_t* cells, int grid, int i, std::uint8_t* out) {
  for (int k = 0; k < grid; ++k) {
    int row = 0, col = 0;
    switch (i) {
      case 0: row = 1, col = k; break;
      case 1: row = k, col = grid - 2; break;
      case 2: row = grid - 2, col = grid - 1 - k; break;
      default: row = grid - 1 - k, col = 1; break;
    }
    out[k] = cells[row * grid + col];
  }
}

// The sampling of side i of quad q with a band reaching `band` pixels either side (held to 1..3).
EdgeFitParams sideParams(const Point2 q[4], int i, double band, int max_columns, int iterations,
                         const float* tone) {
  EdgeFitParams params;
  params.tone = tone;
  params.max_columns = max_columns;
  params.iterations = iterations;
  params.band_px = std::clamp(band, 1.0, 3.0);
  // Near a corner the other side's transition is within reach: skip pixels closer to the corner than
  // the band reaches across the other side, which grows as the corner's angle gets sharper.
  const double side = length(q[(i + 1) % 4] - q[i]);
  const double sa = std::max(cornerSine(q, i), 0.2);
  const double sb = std::max(cornerSine(q, (i + 1) % 4), 0.2);
  params.corner_gap_px = std::clamp((params.band_px + 1.0) / std::min(sa, sb), 2.0, 0.3 * side);
  return params;
}

// Fits the four sides of quad `q` (clockwise on screen); band and corner gaps per side from the depth of
// one cell of the marker's grid measured at the side's middle. With `undistortion`, each side is fitted as
// a straight line of its frame (frames[i], placed at the side's middle) instead of the image. With the
// marker's printed `cells` (grid x grid, or null), a side whose cells are too shallow for a band clear of
// the border's inner edge is fitted with that edge in the model (where the cells beyond it are white, the
// blurred rise towards them, `white_level` times the outer edge's, is predicted rather than read as the
// outer edge). Returns the number of sides fitted.
int fitSides(const ImageView& image, const Point2 q[4], int grid, const std::uint8_t* cells,
             double white_level, const float* tone, int max_columns, int iterations,
             const UndistortionMap* undistortion, SideFrame frames[4], EdgeLine lines[4], bool ok[4]) {
  bool framed[4] = {false, false, false, false};
  if (undistortion != nullptr) {
    for (int i = 0; i < 4; ++i)
      framed[i] = makeSideFrame(*undistortion, 0.5 * (q[i] + q[(i + 1) % 4]), &frames[i]);
  }
  const auto fit = [&](int i, const EdgeFitParams& params, EdgeLine* line) {
    const Point2 a = q[i];
    const Point2 b = q[(i + 1) % 4];
    if (undistortion == nullptr) return fitEdge(image, a, b, params, line);
    return framed[i] && fitEdgeInFrame(image, *undistortion, frames[i], a, b, params, line);
  };
  SquareHomography hmap;
  const bool have_map = hmap.fit(q);
  // Middles of the sides, and one cell inwards from each, in square coordinates.
  constexpr double kMid[4][2] = {{0.5, 0.0}, {1.0, 0.5}, {0.5, 1.0}, {0.0, 0.5}};
  constexpr double kIn[4][2] = {{0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}, {1.0, 0.0}};
  EdgeFitParams side_params[4];
  double wide_band[4];
  std::uint8_t inner[4][kMaxGrid];
  const bool know_cells = cells != nullptr && grid >= 3 && grid <= kMaxGrid;
  for (int i = 0; i < 4; ++i) {
    const Point2 a = q[i];
    const Point2 b = q[(i + 1) % 4];
    double cell = length(b - a) / grid;
    if (have_map) {
      const Point2 mid = hmap.map(kMid[i][0], kMid[i][1]);
      const Point2 in = hmap.map(kMid[i][0] + kIn[i][0] / grid, kMid[i][1] + kIn[i][1] / grid);
      cell = length(in - mid);
    }
    const bool held_short = cell - kClearanceSpreads * kAssumedSpreadPx < 3.0;
    // Where the band is held short, the inner edge is within a few spreads of it: with the cells known,
    // every fit of this side models that edge.
    const bool modelled = held_short && know_cells;
    if (modelled) innerRow(cells, grid, i, inner[i]);
    const auto sampling = [&](double band) {
      EdgeFitParams p = sideParams(q, i, band, max_columns, iterations, tone);
      if (modelled) {
        p.inner_edge_px = cell;
        p.inner_cells = inner[i];
        p.inner_cell_count = grid;
        p.inner_level = white_level;
      }
      return p;
    };
    EdgeFitParams params = sampling(cell - kClearanceSpreads * kAssumedSpreadPx);
    ok[i] = fit(i, params, &lines[i]);
    // A blurrier image than assumed needs more room where the band was held short by the clearance.
    const double spread = ok[i] ? lines[i].blur_sigma_px : 0.0;
    if (held_short && spread > 1.15 * kAssumedSpreadPx) {
      EdgeLine line;
      const EdgeFitParams wider = sampling(cell - kClearanceSpreads * spread);
      if (fit(i, wider, &line)) {
        lines[i] = line;
        params = wider;
      }
    }
    wide_band[i] = held_short ? cell - 1.0 : 0.0;
    // A band held short can leave too little of the plateaus for the levels and the spread to be told
    // from the offset (the fit's offset variance then explodes), or fail outright (cells of a pixel or two,
    // a blurred or compressed image): then the border cell less a pixel is fitted as well and kept
    // instead, a slightly biased line being better than an undetermined one.
    const EdgeFitParams wide = sampling(wide_band[i]);
    if (held_short && wide.band_px > params.band_px &&
        (!ok[i] || lines[i].offset_inflation > kMaxOffsetInflation)) {
      EdgeLine wide_line;
      if (fit(i, wide, &wide_line) &&
          (!ok[i] || lines[i].cov[1][1] > kNarrowVarianceRatio * wide_line.cov[1][1])) {
        lines[i] = wide_line;
        params = wide;
        ok[i] = true;
      }
    }
    side_params[i] = params;
  }
  // The typical residual: the median of the fitted sides (the mean of the middle two of four).
  double res[4];
  int n = 0;
  for (int i = 0; i < 4; ++i) {
    if (ok[i]) res[n++] = lines[i].residual_grey;
  }
  std::sort(res, res + n);
  const double typical = n == 0 ? 0.0 : (n % 2 ? res[n / 2] : 0.5 * (res[n / 2 - 1] + res[n / 2]));
  int fitted = 0;
  for (int i = 0; i < 4; ++i) {
    EdgeFitParams& params = side_params[i];
    // A band held short that fitted suspectly is widened to the border cell less a pixel.
    if ((!ok[i] || suspect(lines[i], typical)) && wide_band[i] > params.band_px) {
      EdgeLine line;
      EdgeFitParams wider = sideParams(q, i, wide_band[i], max_columns, iterations, tone);
      wider.inner_edge_px = params.inner_edge_px;
      wider.inner_cells = params.inner_cells;
      wider.inner_cell_count = params.inner_cell_count;
      wider.inner_level = params.inner_level;
      if (fit(i, wider, &line) && !suspect(line, typical)) {
        lines[i] = line;
        params = wider;
        ok[i] = true;
      }
    }
    // A failed or suspect fit is tried again in narrower bands, then given up.
    while ((!ok[i] || suspect(lines[i], typical)) && params.band_px > 1.0) {
      params.band_px = std::max(1.0, 0.6 * params.band_px);
      ok[i] = fit(i, params, &lines[i]);
    }
    if (ok[i] && suspect(lines[i], typical)) ok[i] = false;
    fitted += ok[i];
  }
  return fitted;
}

// The sides' covariances scaled by the ratio of a correlation-robust variance to the white-noise one,
// pooled over the marker's fitted sides (weighted by their stretches) because one side has too few
// stretches to estimate a variance well, and never below the white-noise covariance. The ratio is the
// geometric mean of the cluster sandwich's (EdgeLine::robust_ratio), which the fitted levels shrink by
// absorbing part of each stretch's error, and the jackknife's (EdgeLine::jackknife_ratio), which that
// leverage inflates by about as much: between the two, as the leverage-corrected sandwich is.
void inflateForCorrelation(EdgeLine lines[4], const bool ok[4]) {
  double cluster[2] = {0.0, 0.0};
  double jackknife[2] = {0.0, 0.0};
  double weight = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (!ok[k] || lines[k].clusters < 2) continue;
    for (int i = 0; i < 2; ++i) {
      cluster[i] += lines[k].clusters * lines[k].robust_ratio[i];
      jackknife[i] += lines[k].clusters * lines[k].jackknife_ratio[i];
    }
    weight += lines[k].clusters;
  }
  if (weight <= 0.0) return;
  const double angle = std::max(1.0, std::sqrt(cluster[0] * jackknife[0]) / weight);
  const double offset = std::max(1.0, std::sqrt(cluster[1] * jackknife[1]) / weight);
  for (int k = 0; k < 4; ++k) {
    if (!ok[k]) continue;
    lines[k].cov[0][0] *= angle;
    lines[k].cov[1][1] *= offset;
    lines[k].cov[0][1] *= std::sqrt(angle * offset);
    lines[k].cov[1][0] = lines[k].cov[0][1];
  }
}

// The joint covariance of the 8 corner coordinates: corner c is the intersection of side c-1 and side c,
// so corners c and c+1 share side c. Cov(p_c, p_d) = sum over shared sides k of J_c,k C_k J_d,k^T.
void jointCovariance(const EdgeLine lines[4], const bool have[4], const double jac[4][2][2][2],
                     MarkerDetection* det) {
  for (auto& row : det->corners_cov_px2) {
    for (double& v : row) v = 0.0;
  }
  // Side k enters corner k (as its second line, index 1) and corner k+1 (as its first, index 0).
  for (int k = 0; k < 4; ++k) {
    const int c_a = k;            // uses side k as line 1
    const int c_b = (k + 1) % 4;  // uses side k as line 0
    const double(*C)[2] = lines[k].cov;
    const int users[2] = {c_a, c_b};
    const int slot[2] = {1, 0};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        const int ci = users[i], cj = users[j];
        if (!have[ci] || !have[cj]) continue;
        const double(*Ji)[2] = jac[ci][slot[i]];
        const double(*Jj)[2] = jac[cj][slot[j]];
        for (int r = 0; r < 2; ++r) {
          for (int s = 0; s < 2; ++s) {
            double v = 0.0;
            for (int a = 0; a < 2; ++a) {
              for (int b = 0; b < 2; ++b) v += Ji[r][a] * C[a][b] * Jj[s][b];
            }
            det->corners_cov_px2[2 * ci + r][2 * cj + s] += v;
          }
        }
      }
    }
  }
  // Corners left at the pixel level: their own block only.
  for (int c = 0; c < 4; ++c) {
    if (have[c]) continue;
    det->corners_cov_px2[2 * c][2 * c] = det->corner_cov_px2[c][0];
    det->corners_cov_px2[2 * c][2 * c + 1] = det->corners_cov_px2[2 * c + 1][2 * c] =
        det->corner_cov_px2[c][1];
    det->corners_cov_px2[2 * c + 1][2 * c + 1] = det->corner_cov_px2[c][2];
  }
}

}  // namespace

void setCoarseCornerSigma(MarkerDetection* det, int c) {
  const double v = kCoarseCornerSigmaPx * kCoarseCornerSigmaPx;
  for (int k = 0; k < 8; ++k) {
    det->corners_cov_px2[2 * c][k] = det->corners_cov_px2[k][2 * c] = 0.0;
    det->corners_cov_px2[2 * c + 1][k] = det->corners_cov_px2[k][2 * c + 1] = 0.0;
  }
  det->corners_cov_px2[2 * c][2 * c] = v;
  det->corners_cov_px2[2 * c + 1][2 * c + 1] = v;
  det->corner_sigma_px[c] = kCoarseCornerSigmaPx;
  det->corner_cov_px2[c][0] = v;
  det->corner_cov_px2[c][1] = 0.0;
  det->corner_cov_px2[c][2] = v;
}

void refineCorners(const ImageView& image, int grid, MarkerDetection* det,
                   const UndistortionMap* undistortion, double white_level, const float* tone) {
  // The detection's corners are in printed order, which keeps the quad's clockwise cyclic order.
  Point2 q[4];
  for (int i = 0; i < 4; ++i) q[i] = det->corners[i];
  const double max_shift = 0.25 * std::min(length(q[1] - q[0]), length(q[3] - q[0]));
  EdgeLine lines[4];
  SideFrame frames[4];
  bool ok[4];
  Point2 refined[4];
  double cov[4][3];
  double jac[4][2][2][2];  // corner c: d(corner) / d(line prev, line c)
  bool have[4] = {false, false, false, false};
  // A coded marker's printed cells: the sides of shallow cells are fitted with the border's inner edge.
  std::uint8_t cells[kMaxGrid * kMaxGrid];
  const bool have_cells = det->kind == MarkerKind::kDictionary && grid <= kMaxGrid &&
                          dictionary(det->dictionary).marker_size + 2 == grid;
  if (have_cells) markerCells(dictionary(det->dictionary), det->id, cells);
  // The bands and corner gaps are placed from the current corners. When the fit moves a corner by more
  // than kReplaceShiftPx they were placed from a poor estimate (pixels near a corner in the band, the band
  // off the edge): the sides are fitted again from the refined corners.
  for (int pass = 0; pass < 2; ++pass) {
    if (fitSides(image, q, grid, have_cells ? cells : nullptr, white_level, tone, 32, 6, undistortion, frames,
                 lines, ok) == 0)
      break;
    inflateForCorrelation(lines, ok);
    for (int c = 0; c < 4; ++c) {
      const int prev = (c + 3) % 4;
      Point2 p;
      double cv[3];
      const bool crossed =
          ok[prev] && ok[c] &&
          (undistortion == nullptr ? intersectEdges(lines[prev], lines[c], &p, cv, jac[c])
                                   : intersectInFrames(*undistortion, lines[prev], frames[prev], lines[c],
                                                       frames[c], &p, cv, jac[c]));
      have[c] = crossed && length(p - det->corners[c]) <= std::max(max_shift, 2.0);
      if (have[c]) {
        refined[c] = p;
        for (int k = 0; k < 3; ++k) cov[c][k] = cv[k];
      }
    }
    double moved = 0.0;
    for (int c = 0; c < 4; ++c) {
      if (!have[c]) continue;
      moved = std::max(moved, length(refined[c] - q[c]));
      q[c] = refined[c];
    }
    if (moved <= kReplaceShiftPx) break;
  }
  for (int c = 0; c < 4; ++c) {
    if (!have[c]) {
      setCoarseCornerSigma(det, c);
      continue;
    }
    det->corners[c] = refined[c];
    det->corner_cov_px2[c][0] = cov[c][0];
    det->corner_cov_px2[c][1] = cov[c][1];
    det->corner_cov_px2[c][2] = cov[c][2];
    det->corner_sigma_px[c] = std::sqrt(0.5 * (cov[c][0] + cov[c][2]));
  }
  jointCovariance(lines, have, jac, det);
}

}  // namespace fidpose
