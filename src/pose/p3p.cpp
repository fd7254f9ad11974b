// SPDX-License-Identifier: Apache-2.0
#include "pose/p3p.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace fidpose {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Input checks. A triangle is "collinear" when twice its area is below kCollinear times its longest side
// squared, i.e. its height over the longest side is below 1e-6 of that side.
constexpr double kUnitTolerance = 1e-6;
constexpr double kCollinear = 1e-6;
constexpr double kCoincidentBearingCos = 1.0 - 1e-12;
constexpr int kRefineIterations = 5;

// Real roots of c3 x^3 + c2 x^2 + c1 x + c0 (c3 != 0), each polished by Newton's method. Returns the count.
int solveCubic(double c3, double c2, double c1, double c0, double roots[3]) {
  const double a = c2 / c3, b = c1 / c3, c = c0 / c3;
  // Depressed cubic x = z - a/3: z^3 + p z + q = 0.
  const double p = b - a * a / 3.0;
  const double q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double disc = 0.25 * q * q + p * p * p / 27.0;
  int n = 0;
  if (disc > 0.0) {
    // One real root (Cardano), in the form without cancellation.
    const double u = std::cbrt(-0.5 * q - std::copysign(std::sqrt(disc), q));
    const double z = (u != 0.0) ? u - p / (3.0 * u) : 0.0;
    roots[n++] = z - a / 3.0;
  } else {
    // Three real roots (trigonometric form); p <= 0 here.
    const double r = std::sqrt(std::max(-p / 3.0, 0.0));
    const double arg = (r > 0.0) ? std::clamp(-0.5 * q / (r * r * r), -1.0, 1.0) : 0.0;
    const double phi = std::acos(arg) / 3.0;
    // cos(phi -/+ 2 pi/3) from cos(phi) and sin(phi): one sine and cosine for all three roots.
    const double cos_phi = std::cos(phi), sin_phi = std::sin(phi);
    constexpr double kHalfSqrt3 = 0.86602540378443864676;
    roots[n++] = 2.0 * r * cos_phi - a / 3.0;
    roots[n++] = 2.0 * r * (-0.5 * cos_phi + kHalfSqrt3 * sin_phi) - a / 3.0;
    roots[n++] = 2.0 * r * (-0.5 * cos_phi - kHalfSqrt3 * sin_phi) - a / 3.0;
  }
  for (int i = 0; i < n; ++i) {
    double x = roots[i];
    for (int it = 0; it < 2; ++it) {
      const double f = ((x + a) * x + b) * x + c;
      const double df = (3.0 * x + 2.0 * a) * x + b;
      if (df == 0.0) break;
      x -= f / df;
    }
    if (std::isfinite(x)) roots[i] = x;
  }
  return n;
}

// A unit vector spanning the null space of the rank-2 symmetric matrix M: the largest cross product of
// two of its rows. Returns false when M is (numerically) of rank < 2.
bool nullVector(const Matrix3d& M, Vector3d* v) {
  const Vector3d c01 = M.row(0).transpose().cross(M.row(1).transpose());
  const Vector3d c02 = M.row(0).transpose().cross(M.row(2).transpose());
  const Vector3d c12 = M.row(1).transpose().cross(M.row(2).transpose());
  const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
  const Vector3d& best = (n01 >= n02 && n01 >= n12) ? c01 : (n02 >= n12 ? c02 : c12);
  const double n = std::max({n01, n02, n12});
  if (!(n > 0.0)) return false;
  *v = best / std::sqrt(n);
  return true;
}

// Eigendecomposition of a symmetric 3x3 matrix with one known zero eigenvalue (Algorithm 2 of the paper):
// e3 spans the null space, sigma1 (largest magnitude) and sigma2 are the roots of
// sigma^2 - trace sigma + (sum of principal 2x2 minors) = 0, e1 the eigenvector of sigma1, e2 = e3 x e1.
bool eigenKnownZero(const Matrix3d& D, Vector3d* e1, Vector3d* e2, Vector3d* e3, double* sigma1,
                    double* sigma2) {
  if (!nullVector(D, e3)) return false;
  const double tr = D.trace();
  const double minors = D(0, 0) * D(1, 1) - D(0, 1) * D(0, 1) + D(0, 0) * D(2, 2) - D(0, 2) * D(0, 2) +
                        D(1, 1) * D(2, 2) - D(1, 2) * D(1, 2);
  const double half = 0.5 * tr;
  const double root = std::sqrt(std::max(half * half - minors, 0.0));
  const double s1 = half + std::copysign(root, half);  // the larger in magnitude, no cancellation
  const double s2 = (s1 != 0.0) ? minors / s1 : 0.0;
  if (!nullVector(D - s1 * Matrix3d::Identity(), e1)) return false;
  *e2 = e3->cross(*e1);
  *sigma1 = s1;
  *sigma2 = s2;
  return true;
}

// Gauss-Newton on the three distance constraints
//   r_ij = l_i^2 + l_j^2 - 2 b_ij l_i l_j - a_ij,  (ij) = (12), (13), (23).
void refineDepths(const double a[3], const double b[3], Vector3d* lambda) {
  Vector3d l = *lambda;
  for (int it = 0; it < kRefineIterations; ++it) {
    const Vector3d r(l[0] * l[0] + l[1] * l[1] - 2.0 * b[0] * l[0] * l[1] - a[0],
                     l[0] * l[0] + l[2] * l[2] - 2.0 * b[1] * l[0] * l[2] - a[1],
                     l[1] * l[1] + l[2] * l[2] - 2.0 * b[2] * l[1] * l[2] - a[2]);
    if (r.cwiseAbs().maxCoeff() <= 1e-13 * std::max({a[0], a[1], a[2]})) break;
    Matrix3d J;
    J << 2.0 * (l[0] - b[0] * l[1]), 2.0 * (l[1] - b[0] * l[0]), 0.0,  //
        2.0 * (l[0] - b[1] * l[2]), 0.0, 2.0 * (l[2] - b[1] * l[0]),   //
        0.0, 2.0 * (l[1] - b[2] * l[2]), 2.0 * (l[2] - b[2] * l[1]);
    const double det = J.determinant();
    if (!(std::abs(det) > 0.0)) break;
    const Vector3d step = J.inverse() * r;
    const Vector3d next = l - step;
    if (!next.allFinite()) break;
    l = next;
  }
  *lambda = l;
}

// True when every coordinate is finite: a NaN or an infinity makes the sum NaN or infinite (values whose
// sum overflows are far outside any sensible geometry and are rejected as well).
bool allFinite(const std::array<Vector3d, 3>& v) { return std::isfinite((v[0] + v[1] + v[2]).sum()); }

}  // namespace

Status solveP3P(const std::array<Vector3d, 3>& bearings_C, const std::array<Vector3d, 3>& points_T,
                P3PSolutions* out) {
  out->count = 0;
  if (!allFinite(bearings_C) || !allFinite(points_T))
    return Status::failure(StatusCode::kInvalidArgument, "P3P input is not finite");
  for (const Vector3d& y : bearings_C)
    if (std::abs(y.squaredNorm() - 1.0) > 2.0 * kUnitTolerance)
      return Status::failure(StatusCode::kInvalidArgument, "P3P bearing is not a unit vector");
  const Vector3d& y1 = bearings_C[0];
  const Vector3d& y2 = bearings_C[1];
  const Vector3d& y3 = bearings_C[2];
  const Vector3d& x1 = points_T[0];
  const Vector3d& x2 = points_T[1];
  const Vector3d& x3 = points_T[2];

  // Eq. (3): a_ij = |x_i - x_j|^2, b_ij = y_i . y_j.
  const Vector3d d12 = x1 - x2, d13 = x1 - x3, d23 = x2 - x3;
  const double a12 = d12.squaredNorm(), a13 = d13.squaredNorm(), a23 = d23.squaredNorm();
  const Vector3d normal = d12.cross(d13);
  const double a_max = std::max({a12, a13, a23});
  if (!(normal.norm() > kCollinear * a_max))
    return Status::failure(StatusCode::kDegenerate, "P3P points are collinear or coincident");
  const double b12 = y1.dot(y2), b13 = y1.dot(y3), b23 = y2.dot(y3);
  if (b12 > kCoincidentBearingCos || b13 > kCoincidentBearingCos || b23 > kCoincidentBearingCos)
    return Status::failure(StatusCode::kDegenerate, "P3P bearings coincide");
  const double a[3] = {a12, a13, a23};
  const double b[3] = {b12, b13, b23};

  // D1 = a23 M12 - a12 M23 and D2 = a23 M13 - a13 M23, with Lambda^T M_ij Lambda = a_ij the distance
  // constraints; both vanish at every solution.
  Matrix3d D1, D2;
  D1 << a23, -a23 * b12, 0.0,            //
      -a23 * b12, a23 - a12, a12 * b23,  //
      0.0, a12 * b23, -a12;
  D2 << a23, 0.0, -a23 * b13,  //
      0.0, -a13, a13 * b23,    //
      -a23 * b13, a13 * b23, a23 - a13;

  // det(D1 + gamma D2) = c3 gamma^3 + c2 gamma^2 + c1 gamma + c0, expanded by columns.
  auto det3 = [](const Vector3d& u, const Vector3d& v, const Vector3d& w) { return u.dot(v.cross(w)); };
  const Vector3d p0 = D1.col(0), p1 = D1.col(1), p2 = D1.col(2);
  const Vector3d q0 = D2.col(0), q1 = D2.col(1), q2 = D2.col(2);
  const double c3 = det3(q0, q1, q2);
  const double c2 = det3(p0, q1, q2) + det3(q0, p1, q2) + det3(q0, q1, p2);
  const double c1 = det3(q0, p1, p2) + det3(p0, q1, p2) + det3(p0, p1, q2);
  const double c0 = det3(p0, p1, p2);
  // Departure from the paper: when det(D2) is small the cubic in gamma has a root near infinity; the
  // same degenerate conics are then found as D2 + mu D1 with the reversed cubic in mu = 1/gamma.
  const bool reversed = std::abs(c0) > std::abs(c3);
  double roots[3];
  const int root_count = reversed ? solveCubic(c0, c1, c2, c3, roots) : solveCubic(c3, c2, c1, c0, roots);

  // Inverse of the target triangle's frame X = [d12, d13, d12 x d13] (for R = Y X^-1).
  const double normal_sq = normal.squaredNorm();
  Matrix3d X_inv;
  X_inv.row(0) = d13.cross(normal).transpose() / normal_sq;
  X_inv.row(1) = normal.cross(d12).transpose() / normal_sq;
  X_inv.row(2) = normal.transpose() / normal_sq;

  for (int ri = 0; ri < root_count && out->count == 0; ++ri) {
    const Matrix3d D0 = reversed ? Matrix3d(D2 + roots[ri] * D1) : Matrix3d(D1 + roots[ri] * D2);
    Vector3d e1, e2, e3;
    double sigma1, sigma2;
    if (!eigenKnownZero(D0, &e1, &e2, &e3, &sigma1, &sigma2)) continue;
    // Lambda^T D0 Lambda = sigma1 (e1.L)^2 + sigma2 (e2.L)^2 = 0 needs sigma1 sigma2 <= 0: two planes
    // (e1 -/+ s e2).L = 0 with s = sqrt(-sigma2/sigma1). A definite D0 belongs to a root without real rays.
    if (!(sigma1 != 0.0) || sigma2 / sigma1 > 1e-12) continue;
    const double s = std::sqrt(std::max(-sigma2 / sigma1, 0.0));
    // Of D1 and D2 (equal up to a factor on each plane) use the one not scaled down by the root.
    const Matrix3d& D = (reversed ? std::abs(roots[ri]) <= 1.0 : std::abs(roots[ri]) > 1.0) ? D2 : D1;
    for (int sign = -1; sign <= 1; sign += 2) {
      // Departure from the paper: the plane (e1 + sign s e2).L = 0 is spanned by e3 and s e1 - sign e2;
      // with L = alpha u + beta w, L^T D L = A alpha^2 + 2 B alpha beta + C beta^2 = 0.
      const Vector3d& u = e3;
      const Vector3d w = s * e1 - sign * e2;
      const Vector3d Du = D * u, Dw = D * w;
      const double A = u.dot(Du), B = u.dot(Dw), C = w.dot(Dw);
      const double disc = B * B - A * C;
      if (disc < 0.0) continue;
      const double sq = std::sqrt(disc);
      Vector3d rays[2];
      int ray_count = 0;
      const double big = -B - std::copysign(sq, B);  // no cancellation
      if (std::abs(A) >= std::abs(C)) {
        // alpha/beta = big / A or C / big.
        if (A != 0.0) rays[ray_count++] = (big / A) * u + w;
        if (big != 0.0) rays[ray_count++] = (C / big) * u + w;
      } else {
        // beta/alpha = big / C or A / big.
        rays[ray_count++] = u + (big / C) * w;
        if (big != 0.0) rays[ray_count++] = u + (A / big) * w;
      }
      if (sq == 0.0 && ray_count == 2) ray_count = 1;
      for (int k = 0; k < ray_count; ++k) {
        Vector3d l = rays[k];
        if (l.sum() < 0.0) l = -l;
        if (!(l.minCoeff() > 0.0)) continue;
        // Scale from the distance constraint with the largest chord (best conditioned).
        const double m12 = l[0] * l[0] + l[1] * l[1] - 2.0 * b12 * l[0] * l[1];
        const double m13 = l[0] * l[0] + l[2] * l[2] - 2.0 * b13 * l[0] * l[2];
        const double m23 = l[1] * l[1] + l[2] * l[2] - 2.0 * b23 * l[1] * l[2];
        double scale_sq;
        if (m12 >= m13 && m12 >= m23) {
          scale_sq = a12 / m12;
        } else if (m13 >= m23) {
          scale_sq = a13 / m13;
        } else {
          scale_sq = a23 / m23;
        }
        if (!(scale_sq > 0.0) || !std::isfinite(scale_sq)) continue;
        l *= std::sqrt(scale_sq);
        refineDepths(a, b, &l);
        if (!(l.minCoeff() > 0.0) || !l.allFinite()) continue;
        bool duplicate = false;
        for (int j = 0; j < out->count; ++j)
          if ((out->solutions[j].depths - l).squaredNorm() <= 1e-18 * l.squaredNorm()) duplicate = true;
        if (duplicate || out->count >= P3PSolutions::kMaxSolutions) continue;

        // The camera-frame triangle Y = [l1 y1 - l2 y2, l1 y1 - l3 y3, cross] is congruent to X: R = Y X^-1.
        const Vector3d p1_C = l[0] * y1, p2_C = l[1] * y2, p3_C = l[2] * y3;
        const Vector3d e12 = p1_C - p2_C, e13 = p1_C - p3_C;
        Matrix3d Y;
        Y.col(0) = e12;
        Y.col(1) = e13;
        Y.col(2) = e12.cross(e13);
        P3PSolution& sol = out->solutions[out->count];
        sol.R_C_T = Y * X_inv;
        sol.t_C_T = (p1_C + p2_C + p3_C - sol.R_C_T * (x1 + x2 + x3)) / 3.0;
        sol.depths = l;
        double residual = 0.0;
        for (int i = 0; i < 3; ++i) {
          const Vector3d p = sol.R_C_T * points_T[i] + sol.t_C_T;
          residual = std::max(residual, (p.normalized() - bearings_C[i]).norm());
        }
        sol.residual = residual;  // finite: the depths and the inputs are
        ++out->count;
      }
    }
  }
  if (out->count == 0)
    return Status::failure(StatusCode::kNotFound, "P3P has no real solution with all points in front");
  return Status::success();
}

}  // namespace fidpose
