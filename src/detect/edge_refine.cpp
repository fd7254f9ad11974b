// SPDX-License-Identifier: Apache-2.0
#include "detect/edge_refine.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "detect/side_frame.hpp"
#include "detect/undistortion_map.hpp"

namespace fidpose {
namespace {

// Phi (standard normal CDF) and phi (density) tabulated on [-kZMax, kZMax], linearly interpolated.
constexpr int kTableSize = 4096;
constexpr double kZMax = 8.0;

struct NormalTables {
  double cdf[kTableSize + 1];
  double pdf[kTableSize + 1];
  NormalTables() {
    for (int i = 0; i <= kTableSize; ++i) {
      const double z = -kZMax + 2.0 * kZMax * i / kTableSize;
      cdf[i] = 0.5 * std::erfc(-z / std::sqrt(2.0));
      pdf[i] = std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
    }
  }
};

const NormalTables& tables() {
  static const NormalTables t;
  return t;
}

inline void normal(double z, double* cdf, double* pdf) {
  const NormalTables& t = tables();
  if (z <= -kZMax) {
    *cdf = 0.0;
    *pdf = 0.0;
    return;
  }
  if (z >= kZMax) {
    *cdf = 1.0;
    *pdf = 0.0;
    return;
  }
  const double f = (z + kZMax) * (kTableSize / (2.0 * kZMax));
  const int i = static_cast<int>(f);
  const double w = f - i;
  *cdf = t.cdf[i] + w * (t.cdf[i + 1] - t.cdf[i]);
  *pdf = t.pdf[i] + w * (t.pdf[i + 1] - t.pdf[i]);
}

// The edge spread cannot be below that of the pixel's own box: the unit square projected on any
// direction has variance 1/12. A fit that wants less is held there (and s left out of the covariance).
constexpr double kMinSpread = 0.28867513459481287;

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;

struct Model {
  double theta = 0.0;  // rotation of the normal from n0
  double rho = 0.0;    // offset along the normal
  double dark = 0.0;
  double contrast = 0.0;
  double s = 0.8;
};

// The border's inner edge of EdgeFitParams: its distance inside the line and the brightness of the cells
// beyond it along the edge (none when w is 0).
struct InnerEdge {
  double w = 0.0;
  const std::uint8_t* cells = nullptr;
  int count = 0;
  double level = 1.0;
  double length = 0.0;  // of the edge a -> b, in the band's coordinates

  InnerEdge(const EdgeFitParams& p, double edge_length) : length(edge_length) {
    if (p.inner_edge_px > 0.0 && p.inner_cells != nullptr && p.inner_cell_count > 0) {
      w = p.inner_edge_px;
      cells = p.inner_cells;
      count = p.inner_cell_count;
      level = p.inner_level;
    }
  }
  [[nodiscard]] bool active() const { return w > 0.0; }
  // g at the band point q (relative to the edge's middle), dir the current line's direction: the cells'
  // brightness blurred along the edge by the spread s, from the cell the point is in and its neighbours.
  [[nodiscard]] double brightness(Point2 q, Point2 dir, double s) const {
    const double cell = length / count;
    const double along = dot(dir, q) + 0.5 * length;
    const int k = std::clamp(static_cast<int>(std::floor(along / cell)), 0, count - 1);
    const double here = cells[k] != 0 ? 1.0 : 0.0;
    const double before = k > 0 && cells[k - 1] != 0 ? 1.0 : 0.0;
    const double after = k + 1 < count && cells[k + 1] != 0 ? 1.0 : 0.0;
    double cdf, pdf;
    double g = here;
    normal(-(along - k * cell) / s, &cdf, &pdf);
    g += (before - here) * cdf;
    normal((along - (k + 1) * cell) / s, &cdf, &pdf);
    g += (after - here) * cdf;
    return g;
  }
};

// A pixel's value as the fit reads it: through the tone curve's inverse when there is one.
inline double level(const EdgeFitParams& p, std::uint8_t grey) {
  return p.tone != nullptr ? static_cast<double>(p.tone[grey]) : static_cast<double>(grey);
}

// The pixel band of an edge: columns (or rows) along the edge's main axis, a range across it.
struct Band {
  bool horizontal;  // iterate over x columns
  int first, last, stride;
  double half_width;
};

template <typename F>
void forEachPixel(const ImageView& img, Point2 a, Point2 d, Point2 n0, Point2 m, double length,
                  const EdgeFitParams& p, const Model& model, F&& f) {
  // Current line: normal n = R(theta) n0, offset rho at m.
  const double ct = std::cos(model.theta), st = std::sin(model.theta);
  const Point2 n = {ct * n0.x - st * n0.y, st * n0.x + ct * n0.y};
  const Point2 dir = {-n.y, n.x};
  const Point2 m_line = m + model.rho * n;  // a point on the current line
  const bool horizontal = std::fabs(dir.x) >= std::fabs(dir.y);
  const double t0 = p.corner_gap_px;
  const double t1 = length - p.corner_gap_px;
  const Point2 s0 = a + t0 * d;
  const Point2 s1 = a + t1 * d;
  double lo = horizontal ? std::min(s0.x, s1.x) : std::min(s0.y, s1.y);
  double hi = horizontal ? std::max(s0.x, s1.x) : std::max(s0.y, s1.y);
  int first = static_cast<int>(std::ceil(lo));
  int last = static_cast<int>(std::floor(hi));
  const int limit = horizontal ? img.width - 1 : img.height - 1;
  first = std::max(first, 0);
  last = std::min(last, limit);
  if (last < first) return;
  const int count = last - first + 1;
  const int stride = (count + p.max_columns - 1) / p.max_columns;
  const double across = horizontal ? std::fabs(n.y) : std::fabs(n.x);  // |d(u)/d(y or x)|
  if (across < 1e-6) return;
  const double reach = p.band_px / across;
  for (int k = first; k <= last; k += stride) {
    // Where the current line crosses this column (row).
    double centre;
    if (horizontal) {
      centre = m_line.y - (k - m_line.x) * n.x / n.y;
    } else {
      centre = m_line.x - (k - m_line.y) * n.y / n.x;
    }
    const int j0 = std::max(static_cast<int>(std::ceil(centre - reach)), 0);
    const int j1 =
        std::min(static_cast<int>(std::floor(centre + reach)), horizontal ? img.height - 1 : img.width - 1);
    for (int j = j0; j <= j1; ++j) {
      const int x = horizontal ? k : j;
      const int y = horizontal ? j : k;
      const Point2 q = {x - m.x, y - m.y};
      const double along = dot(q, d) + 0.5 * length;
      if (along < t0 || along > t1) continue;
      f(q, level(p, img.at(x, y)), n, dir);
    }
  }
}

// The pixels of a straight edge's band in the image.
struct PixelBand {
  const ImageView& img;
  Point2 a, d, n0, m;
  double length;
  const EdgeFitParams& p;
  template <typename F>
  void operator()(const Model& model, F&& f) const {
    forEachPixel(img, a, d, n0, m, length, p, model, f);
  }
};

// The pixels of an edge that is straight in a side frame: the band follows its curve in the image. The
// model's line and a, d, n0, m are in frame coordinates; so is the q handed to f (frame point - m).
template <typename F>
void forEachFramePixel(const ImageView& img, const UndistortionMap& map, const SideFrame& frame, Point2 a,
                       Point2 d, Point2 n0, Point2 m, double length, const EdgeFitParams& p,
                       const Model& model, F&& f) {
  const double ct = std::cos(model.theta), st = std::sin(model.theta);
  const Point2 n = {ct * n0.x - st * n0.y, st * n0.x + ct * n0.y};
  const Point2 dir = {-n.y, n.x};
  const Point2 m_line = m + model.rho * n;
  const bool horizontal = std::fabs(dir.x) >= std::fabs(dir.y);
  const double t0 = p.corner_gap_px;
  const double t1 = length - p.corner_gap_px;
  // The band's ends in the image.
  Point2 e0, e1;
  double unused[2][2];
  if (!map.distort(frame.toNormalized(a + t0 * d), &e0, unused) ||
      !map.distort(frame.toNormalized(a + t1 * d), &e1, unused)) {
    return;
  }
  double lo = horizontal ? std::min(e0.x, e1.x) : std::min(e0.y, e1.y);
  double hi = horizontal ? std::max(e0.x, e1.x) : std::max(e0.y, e1.y);
  int first = static_cast<int>(std::ceil(lo));
  int last = static_cast<int>(std::floor(hi));
  const int limit = horizontal ? img.width - 1 : img.height - 1;
  const int cross_limit = horizontal ? img.height - 1 : img.width - 1;
  first = std::max(first, 0);
  last = std::min(last, limit);
  if (last < first || cross_limit < 1) return;
  const int count = last - first + 1;
  const int stride = (count + p.max_columns - 1) / p.max_columns;
  // Frame point of pixel (k, j) of the column (row) k.
  const auto framePoint = [&](int k, int j, Point2* r) {
    Point2 xn;
    if (!map.at(horizontal ? k : j, horizontal ? j : k, &xn)) return false;
    *r = frame.fromNormalized(xn);
    return true;
  };
  const double span = horizontal ? e1.x - e0.x : e1.y - e0.y;
  for (int k = first; k <= last; k += stride) {
    // Where the line crosses this column (row) in the image: from the chord between the band's ends, Newton
    // steps on the signed distance tabulated at the pixel centres (linear between them). The curve lies
    // within a pixel or two of the chord, so a few steps bracket it.
    const double t = std::fabs(span) > 1e-9 ? (k - (horizontal ? e0.x : e0.y)) / span : 0.0;
    double centre = horizontal ? e0.y + t * (e1.y - e0.y) : e0.x + t * (e1.x - e0.x);
    double slope = 0.0;
    bool located = false;
    for (int it = 0; it < 4; ++it) {
      if (!(std::fabs(centre) < 1e9)) break;
      const int j0 = std::clamp(static_cast<int>(std::floor(centre)), 0, cross_limit - 1);
      Point2 r0, r1;
      if (!framePoint(k, j0, &r0) || !framePoint(k, j0 + 1, &r1)) break;
      const double u0 = dot(n, r0 - m_line);
      slope = dot(n, r1 - m_line) - u0;
      if (std::fabs(slope) < 1e-6) break;
      centre = j0 - u0 / slope;
      located = true;
      if (centre >= j0 && centre <= j0 + 1) break;
    }
    if (!located) continue;
    const double reach = p.band_px / std::fabs(slope);
    const int j0 = std::max(static_cast<int>(std::ceil(centre - reach)), 0);
    const int j1 = std::min(static_cast<int>(std::floor(centre + reach)), cross_limit);
    for (int j = j0; j <= j1; ++j) {
      Point2 r;
      if (!framePoint(k, j, &r)) continue;
      const Point2 q = r - m;
      const double along = dot(q, d) + 0.5 * length;
      if (along < t0 || along > t1) continue;
      f(q, level(p, horizontal ? img.at(k, j) : img.at(j, k)), n, dir);
    }
  }
}

struct FrameBand {
  const ImageView& img;
  const UndistortionMap& map;
  const SideFrame& frame;
  Point2 a, d, n0, m;
  double length;
  const EdgeFitParams& p;
  template <typename F>
  void operator()(const Model& model, F&& f) const {
    forEachFramePixel(img, map, frame, a, d, n0, m, length, p, model, f);
  }
};

// The residual of one pixel under the model and its derivatives by (theta, rho, dark, contrast, s).
inline double pixelTerms(Point2 q, double value, Point2 n, Point2 dir, const InnerEdge& inner,
                         const Model& model, double inv_s, double j[5]) {
  const double u = dot(n, q) - model.rho;
  const double z = u * inv_s;
  double cdf, pdf;
  normal(z, &cdf, &pdf);
  // The step's shape (in units of the contrast), its derivatives by u and by s.
  double shape = cdf;
  double d_u = pdf * inv_s;
  double d_s = -pdf * z * inv_s;
  if (inner.active()) {
    const double b = inner.level * inner.brightness(q, dir, model.s);
    if (b > 0.0) {
      // The step back up at u = -w: b Phi(-z2), z2 = (u + w) / s.
      const double z2 = (u + inner.w) * inv_s;
      double cdf2, pdf2;
      normal(-z2, &cdf2, &pdf2);
      shape += b * cdf2;
      d_u -= b * pdf2 * inv_s;
      d_s += b * pdf2 * z2 * inv_s;
    }
  }
  const double g = model.contrast * d_u;  // d(prediction)/du
  // du/dtheta = dir . q (rotating n by +theta moves it towards dir); du/drho = -1.
  j[0] = g * dot(dir, q);
  j[1] = -g;
  j[2] = 1.0;
  j[3] = shape;
  j[4] = model.contrast * d_s;
  return value - (model.dark + model.contrast * shape);
}

// Normal equations of the model at the current parameters. Returns the number of pixels.
template <typename Band>
int accumulate(const Band& band, const InnerEdge& inner, const Model& model, Mat5* jtj, Vec5* jtr,
               double* ssr) {
  // Upper triangle of J^T J, row by row, and J^T r, in plain accumulators.
  double h[15] = {};
  double g5[5] = {};
  double sum_r2 = 0.0;
  int count = 0;
  const double inv_s = 1.0 / model.s;
  band(model, [&](Point2 q, double value, Point2 n, Point2 dir) {
    double j[5];
    const double r = pixelTerms(q, value, n, dir, inner, model, inv_s, j);
    int k = 0;
    for (int row = 0; row < 5; ++row) {
      for (int col = row; col < 5; ++col) h[k++] += j[row] * j[col];
      g5[row] += j[row] * r;
    }
    sum_r2 += r * r;
    ++count;
  });
  int k = 0;
  for (int row = 0; row < 5; ++row) {
    for (int col = row; col < 5; ++col, ++k) {
      (*jtj)(row, col) = h[k];
      (*jtj)(col, row) = h[k];
    }
    (*jtr)(row) = g5[row];
  }
  *ssr = sum_r2;
  return count;
}

// Stretches of the edge whose pixels are pooled into one score for the cluster-robust covariance: long
// enough to hold the correlation of neighbouring pixels' errors (a blur after the noise, a demosaic, a
// JPEG block of 8), at most kMaxClusters along an edge.
constexpr double kClusterPx = 8.0;
constexpr int kMaxClusters = 64;

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// What the last pass over the band gathers at the solution: the cluster-robust ("sandwich") estimate of
// the score's covariance, the sum over stretches of the edge of g g^T with g the stretch's sum of J^T r
// (unlike the residual variance times J^T J it holds when neighbouring pixels' errors are correlated or of
// unequal variance); and the terms of a sixth parameter, a gain slope kappa along the edge that scales
// both levels, I = (dark + contrast * shape) (1 + kappa t), t along the edge from its middle: vignetting
// or uneven light, which would otherwise turn the fitted line (where the levels are higher, a step of
// fixed levels fits further towards the dark side). Index 5 of the scores is kappa's.
struct SolutionTerms {
  Mat6 meat = Mat6::Zero();  ///< sum over stretches of g g^T, g = (J^T r, J_kappa^T r)
  Vec5 jtk = Vec5::Zero();   ///< J^T J_kappa
  double ktk = 0.0;          ///< J_kappa^T J_kappa
  double ktr = 0.0;          ///< J_kappa^T r
  int clusters = 0;          ///< stretches with pixels
};

template <typename Band>
void solutionTerms(const Band& band, const InnerEdge& inner, const Model& model, double t0, double t1,
                   double length, SolutionTerms* out) {
  double g[kMaxClusters][6] = {};
  bool used[kMaxClusters] = {};
  double jtk[5] = {};
  double ktk = 0.0, ktr = 0.0;
  const double cluster = std::max(kClusterPx, (t1 - t0) / kMaxClusters);
  const double inv_s = 1.0 / model.s;
  band(model, [&](Point2 q, double value, Point2 n, Point2 dir) {
    double j[5];
    const double r = pixelTerms(q, value, n, dir, inner, model, inv_s, j);
    const double t = dot(dir, q);
    const double jk = t * (value - r);  // d(prediction)/dkappa at kappa = 0
    const double along = t + 0.5 * length;
    const int c = std::clamp(static_cast<int>((along - t0) / cluster), 0, kMaxClusters - 1);
    used[c] = true;
    for (int k = 0; k < 5; ++k) {
      g[c][k] += j[k] * r;
      jtk[k] += j[k] * jk;
    }
    g[c][5] += jk * r;
    ktk += jk * jk;
    ktr += jk * r;
  });
  out->meat.setZero();
  out->clusters = 0;
  for (int c = 0; c < kMaxClusters; ++c) {
    if (!used[c]) continue;
    ++out->clusters;
    const Eigen::Map<const Vec6> gc(g[c]);
    out->meat += gc * gc.transpose();
  }
  out->jtk = Eigen::Map<const Vec5>(jtk);
  out->ktk = ktk;
  out->ktr = ktr;
}

// The fit of the edge model to the pixels of `band`, its initial line through m with normal n0.
template <typename Band>
bool fitLine(const Band& band, Point2 n0, Point2 m, double length, const EdgeFitParams& p, EdgeLine* line) {
  const InnerEdge inner(p, length);
  // Initial levels from the two sides of the initial line (the dark side short of the inner edge).
  Model model;
  {
    const double dark_from = inner.active() ? -std::max(0.75, inner.w - 0.5) : -1e9;
    const double dark_to = inner.active() ? -0.5 : -0.75;
    double dark_sum = 0, bright_sum = 0;
    int dark_n = 0, bright_n = 0;
    band(model, [&](Point2 q, double v, Point2 n, Point2) {
      const double u = dot(n, q);
      if (u < dark_to && u >= dark_from) {
        dark_sum += v;
        ++dark_n;
      } else if (u > 0.75) {
        bright_sum += v;
        ++bright_n;
      }
    });
    if (dark_n < 3 || bright_n < 3) return false;
    model.dark = dark_sum / dark_n;
    model.contrast = bright_sum / bright_n - model.dark;
    if (model.contrast < 4.0) return false;
  }

  Mat5 jtj;
  Vec5 jtr;
  double ssr = 0.0;
  int count = accumulate(band, inner, model, &jtj, &jtr, &ssr);
  double lambda = 1e-3;
  for (int it = 0; it < p.iterations && count >= 8; ++it) {
    Mat5 damped = jtj;
    damped.diagonal() *= (1.0 + lambda);
    const Vec5 step = damped.ldlt().solve(jtr);
    if (!step.allFinite()) return false;
    Model trial = model;
    trial.theta += step(0);
    trial.rho += step(1);
    trial.dark += step(2);
    trial.contrast += step(3);
    trial.s += step(4);
    if (trial.s < kMinSpread) trial.s = kMinSpread;
    if (trial.s > 6.0 || std::fabs(trial.rho) > p.band_px + 1.0 || std::fabs(trial.theta) > 0.5) return false;
    Mat5 jtj2;
    Vec5 jtr2;
    double ssr2 = 0.0;
    const int count2 = accumulate(band, inner, trial, &jtj2, &jtr2, &ssr2);
    // The pixel set follows the line, so compare mean squared residuals.
    if (count2 >= 8 && ssr2 / count2 <= ssr / count * (1.0 + 1e-9)) {
      // Converged when the line moves by less than a thousandth of a pixel.
      const bool small = std::fabs(step(1)) < 1e-3 && std::fabs(step(0)) * length < 1e-3;
      model = trial;
      jtj = jtj2;
      jtr = jtr2;
      ssr = ssr2;
      count = count2;
      lambda = std::max(lambda * 0.1, 1e-7);
      if (small) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e4) break;
    }
  }
  if (count < 8 || model.contrast < 4.0) return false;

  // With s pinned at its bound, a four-parameter fit.
  const bool pinned = model.s <= kMinSpread * (1.0 + 1e-9);
  int params_used = pinned ? 4 : 5;
  Mat5 inv = Mat5::Zero();
  if (pinned) {
    inv.topLeftCorner<4, 4>() = jtj.topLeftCorner<4, 4>().inverse();
  } else {
    inv = jtj.inverse();
  }
  if (!inv.allFinite()) return false;
  SolutionTerms terms;
  const double t0 = p.corner_gap_px, t1 = length - p.corner_gap_px;
  solutionTerms(band, inner, model, t0, t1, length, &terms);
  const int clusters = terms.clusters;
  const double cluster_factor = clusters >= 2 ? clusters / (clusters - 1.0) : 1.0;
  if (pinned) {
    terms.jtk(4) = 0.0;
    terms.meat.row(4).setZero();
    terms.meat.col(4).setZero();
  }

  // The score test of the gain slope at the five-parameter solution: its score J_kappa^T r, with the
  // other parameters' share projected out, against its variance (the larger of the white-noise and the
  // cluster-robust one). Significant at three standard errors, the slope is fitted with the rest: one
  // Gauss-Newton step of the six parameters from here, the covariance from the six-parameter matrix.
  Mat6 inv6 = Mat6::Zero();
  Vec6 adjust =
      Vec6::Zero();  // the score of kappa less the other parameters' share: a^T g, a = (-inv jtk, 1)
  adjust.head<5>() = -inv * terms.jtk;
  adjust(5) = 1.0;
  const double schur = terms.ktk - terms.jtk.dot(inv * terms.jtk);
  bool with_gain = false;
  {
    const double white = ssr / (count - params_used) * schur;
    // Centred: under uneven light every stretch's score has the same sign, which is the signal itself.
    const double robust =
        clusters >= 2 ? cluster_factor * (adjust.dot(terms.meat * adjust) - terms.ktr * terms.ktr / clusters)
                      : 0.0;
    const double score_var = std::max(white, clusters >= 2 ? robust : 0.0);
    with_gain = schur > 0.0 && score_var > 0.0 && terms.ktr * terms.ktr > 9.0 * score_var && count > 12;
  }
  if (with_gain) {
    Mat6 a = Mat6::Zero();
    a.topLeftCorner<5, 5>() = jtj;
    a.block<5, 1>(0, 5) = terms.jtk;
    a.block<1, 5>(5, 0) = terms.jtk.transpose();
    a(5, 5) = terms.ktk;
    if (pinned) {
      a.row(4).setZero();
      a.col(4).setZero();
      a(4, 4) = 1.0;
    }
    inv6 = a.inverse();
    if (pinned) inv6(4, 4) = 0.0;
    Vec6 b;
    b.head<5>() = jtr;
    b(5) = terms.ktr;
    if (pinned) b(4) = 0.0;
    const Vec6 step = inv6 * b;
    if (inv6.allFinite() && step.allFinite() && std::fabs(step(5)) * length < 1.0) {
      model.theta += step(0);
      model.rho += step(1);
      model.dark += step(2);
      model.contrast += step(3);
      if (!pinned) model.s = std::max(model.s + step(4), kMinSpread);
      ssr = std::max(ssr - step.dot(b), 0.0);
      ++params_used;
      line->gain_slope = step(5);
    } else {
      with_gain = false;
    }
  }
  const double var = ssr / (count - params_used);
  const Eigen::Matrix2d cov = with_gain ? Eigen::Matrix2d((inv6 * var).topLeftCorner<2, 2>())
                                        : Eigen::Matrix2d((inv * var).topLeftCorner<2, 2>());
  if (!cov.allFinite() || cov(0, 0) <= 0.0 || cov(1, 1) <= 0.0) return false;
  // The sandwich inv M inv over stretches of the edge, with the small-sample factor of the cluster-robust
  // estimator; its ratio to the white-noise covariance, per parameter.
  line->clusters = clusters;
  line->robust_ratio[0] = line->robust_ratio[1] = 1.0;
  if (clusters >= 2) {
    const double small_sample = cluster_factor * (count - 1.0) / (count - params_used);
    const Eigen::Matrix2d robust =
        with_gain ? Eigen::Matrix2d((inv6 * terms.meat * inv6).topLeftCorner<2, 2>() * small_sample)
                  : Eigen::Matrix2d((inv * terms.meat.topLeftCorner<5, 5>() * inv).topLeftCorner<2, 2>() *
                                    small_sample);
    if (robust.allFinite() && robust(0, 0) > 0.0 && robust(1, 1) > 0.0) {
      line->robust_ratio[0] = robust(0, 0) / cov(0, 0);
      line->robust_ratio[1] = robust(1, 1) / cov(1, 1);
    }
  }
  const double ct = std::cos(model.theta), st = std::sin(model.theta);
  line->n = {ct * n0.x - st * n0.y, st * n0.x + ct * n0.y};
  line->m = m + model.rho * line->n;
  // Covariance of (theta, rho) about m carries over to the moved point m + rho n unchanged to first order
  // in the offset (the offset is measured along the current normal).
  line->cov[0][0] = cov(0, 0);
  line->cov[0][1] = line->cov[1][0] = cov(0, 1);
  line->cov[1][1] = cov(1, 1);
  line->blur_sigma_px = model.s;
  line->residual_grey = std::sqrt(var);
  line->contrast_grey = model.contrast;
  line->pixels = count;
  line->offset_inflation = jtj(1, 1) > 0.0 ? cov(1, 1) * jtj(1, 1) / var : 1.0;
  if (!with_gain) line->gain_slope = 0.0;
  return true;
}

}  // namespace

void prepareEdgeModel() { (void)tables(); }

bool fitEdge(const ImageView& img, Point2 a, Point2 b, const EdgeFitParams& p, EdgeLine* line) {
  const Point2 ab = b - a;
  const double length = std::sqrt(dot(ab, ab));
  if (length < 2.0 * p.corner_gap_px + 2.0) return false;
  const Point2 d = (1.0 / length) * ab;
  // Outside of a clockwise (y-down) quad: (dy, -dx).
  const Point2 n0 = {d.y, -d.x};
  const Point2 m = a + (0.5 * length) * d;
  return fitLine(PixelBand{img, a, d, n0, m, length, p}, n0, m, length, p, line);
}

bool fitEdgeInFrame(const ImageView& img, const UndistortionMap& map, const SideFrame& frame, Point2 a,
                    Point2 b, const EdgeFitParams& p, EdgeLine* line) {
  Point2 xa, xb;
  if (!map.undistort(a, &xa) || !map.undistort(b, &xb)) return false;
  const Point2 ar = frame.fromNormalized(xa);
  const Point2 ab = frame.fromNormalized(xb) - ar;
  const double length = std::sqrt(dot(ab, ab));
  if (!(length >= 2.0 * p.corner_gap_px + 2.0)) return false;
  const Point2 d = (1.0 / length) * ab;
  const Point2 n0 = {d.y, -d.x};
  const Point2 m = ar + (0.5 * length) * d;
  return fitLine(FrameBand{img, map, frame, ar, d, n0, m, length, p}, n0, m, length, p, line);
}

}  // namespace fidpose
