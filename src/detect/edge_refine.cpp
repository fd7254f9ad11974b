// SPDX-License-Identifier: Apache-2.0
#include "detect/edge_refine.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "detect/edge_band.hpp"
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
  band(model.theta, model.rho, [&](Point2 q, double value, Point2 n, Point2 dir) {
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
// SolutionTerms::jackknife is formed only when no stretch left out multiplies the angle's or the offset's
// variance by more than this.
constexpr double kMaxLeaveOut = 4.0;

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
  /// The jackknife over stretches of the five-parameter fit: the sum over stretches c of d_c d_c^T, d_c
  /// the linearised change of the parameters when c is left out, (J^T J - J_c^T J_c)^-1 J_c^T r_c. Unlike
  /// the cluster sums it is not shrunk by the fitted levels absorbing part of each stretch's error, which
  /// on an edge of few stretches hides much of a correlated noise. Zero when it could not be formed.
  Mat5 jackknife = Mat5::Zero();
  Vec5 jtk = Vec5::Zero();  ///< J^T J_kappa
  double ktk = 0.0;         ///< J_kappa^T J_kappa
  double ktr = 0.0;         ///< J_kappa^T r
  int clusters = 0;         ///< stretches with pixels
};

// The linearised change of the parameters when a stretch is left out, (rest)^-1 g with rest = J^T J less
// the stretch's J_c^T J_c and g its J_c^T r, and the angle's and the offset's variance factors without it
// (the diagonal of rest^-1). Over the first four parameters when the spread is pinned. False when the
// rest is not positive definite.
bool leaveOut(const Mat5& rest, bool pinned, const Vec5& g, Vec5* d, double* v_angle, double* v_offset) {
  // rest = L D L^T by hand: Eigen's general solvers cost ten times as much at this size, once per stretch.
  const int n = pinned ? 4 : 5;
  double l[5][5] = {};
  double diag[5] = {};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      double v = rest(i, j);
      for (int k = 0; k < j; ++k) v -= l[i][k] * l[j][k] * diag[k];
      l[i][j] = v / diag[j];
    }
    double v = rest(i, i);
    for (int k = 0; k < i; ++k) v -= l[i][k] * l[i][k] * diag[k];
    if (!(v > 0.0)) return false;
    diag[i] = v;
  }
  // Three right-hand sides: g, and the unit vectors of the angle and the offset.
  double x[3][5] = {};
  for (int i = 0; i < n; ++i) x[0][i] = g(i);
  x[1][0] = 1.0;
  x[2][1] = 1.0;
  for (auto& col : x) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < i; ++k) col[i] -= l[i][k] * col[k];
    }
    for (int i = 0; i < n; ++i) col[i] /= diag[i];
    for (int i = n - 1; i >= 0; --i) {
      for (int k = i + 1; k < n; ++k) col[i] -= l[k][i] * col[k];
    }
  }
  d->setZero();
  for (int i = 0; i < n; ++i) (*d)(i) = x[0][i];
  *v_angle = x[1][0];
  *v_offset = x[2][1];
  return d->allFinite() && *v_angle > 0.0 && *v_offset > 0.0;
}

template <typename Band>
void solutionTerms(const Band& band, const InnerEdge& inner, const Model& model, double t0, double t1,
                   double length, const Mat5& jtj, const Mat5& inv, bool pinned, SolutionTerms* out) {
  double g[kMaxClusters][6] = {};
  double h[kMaxClusters][15] = {};  // upper triangle of J_c^T J_c
  bool used[kMaxClusters] = {};
  double jtk[5] = {};
  double ktk = 0.0, ktr = 0.0;
  const double cluster = std::max(kClusterPx, (t1 - t0) / kMaxClusters);
  const double inv_s = 1.0 / model.s;
  band(model.theta, model.rho, [&](Point2 q, double value, Point2 n, Point2 dir) {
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
    int idx = 0;
    for (int row = 0; row < 5; ++row) {
      for (int col = row; col < 5; ++col) h[c][idx++] += j[row] * j[col];
    }
    g[c][5] += jk * r;
    ktk += jk * jk;
    ktr += jk * r;
  });
  out->meat.setZero();
  out->jackknife.setZero();
  out->clusters = 0;
  bool jack_ok = true;
  for (int c = 0; c < kMaxClusters; ++c) {
    if (!used[c]) continue;
    ++out->clusters;
    const Eigen::Map<const Vec6> gc(g[c]);
    out->meat += gc * gc.transpose();
    if (!jack_ok) continue;
    Mat5 hc;
    int idx = 0;
    for (int row = 0; row < 5; ++row) {
      for (int col = row; col < 5; ++col) hc(row, col) = hc(col, row) = h[c][idx++];
    }
    Vec5 d;
    double v_angle = 0.0, v_offset = 0.0;
    // A stretch the rest cannot do without (leaving it out multiplies the angle's or the offset's variance
    // by more than kMaxLeaveOut): the leave-one-out fits say nothing of the noise then.
    if (!leaveOut(jtj - hc, pinned, gc.head<5>(), &d, &v_angle, &v_offset) ||
        !(v_angle < kMaxLeaveOut * inv(0, 0)) || !(v_offset < kMaxLeaveOut * inv(1, 1))) {
      jack_ok = false;
      continue;
    }
    out->jackknife += d * d.transpose();
  }
  if (!jack_ok) out->jackknife.setZero();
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
    band(model.theta, model.rho, [&](Point2 q, double v, Point2 n, Point2) {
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
  solutionTerms(band, inner, model, t0, t1, length, jtj, inv, pinned, &terms);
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
    line->jackknife_ratio[0] = line->robust_ratio[0];
    line->jackknife_ratio[1] = line->robust_ratio[1];
    const Eigen::Matrix2d jack = terms.jackknife.topLeftCorner<2, 2>() * ((clusters - 1.0) / clusters);
    const Eigen::Matrix2d white5 = (inv * (ssr / (count - params_used))).topLeftCorner<2, 2>();
    if (jack.allFinite() && jack(0, 0) > 0.0 && jack(1, 1) > 0.0 && white5(0, 0) > 0.0 &&
        white5(1, 1) > 0.0) {
      line->jackknife_ratio[0] = jack(0, 0) / white5(0, 0);
      line->jackknife_ratio[1] = jack(1, 1) / white5(1, 1);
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
  return fitLine(edge_band::PixelBand{img, a, d, n0, m, length, p}, n0, m, length, p, line);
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
  return fitLine(edge_band::FrameBand{img, map, frame, ar, d, n0, m, length, p}, n0, m, length, p, line);
}

}  // namespace fidpose
