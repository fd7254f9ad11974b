// SPDX-License-Identifier: Apache-2.0
#include "detect/edge_intersection.hpp"

#include <cmath>

namespace fidpose {

bool intersectEdges(const EdgeLine& l0, const EdgeLine& l1, Point2* p, double cov[3], double jac[2][2][2]) {
  // n_k . x = c_k, c_k = n_k . m_k.
  const double det = l0.n.x * l1.n.y - l0.n.y * l1.n.x;
  if (std::fabs(det) < 1e-6) return false;
  const double c0 = dot(l0.n, l0.m);
  const double c1 = dot(l1.n, l1.m);
  // N^-1 = 1/det [[n1y, -n0y], [-n1x, n0x]] with rows n0, n1.
  const Point2 col0 = {l1.n.y / det, -l1.n.x / det};  // N^-1 e_0
  const Point2 col1 = {-l0.n.y / det, l0.n.x / det};  // N^-1 e_1
  *p = c0 * col0 + c1 * col1;
  // Perturbing line k by (dtheta, drho): dc_k - dn_k . x = (n'_k . (m_k - x)) dtheta + drho, n' = R(90) n.
  double cxx = 0, cxy = 0, cyy = 0;
  const EdgeLine* lines[2] = {&l0, &l1};
  const Point2 cols[2] = {col0, col1};
  for (int k = 0; k < 2; ++k) {
    const EdgeLine& l = *lines[k];
    const Point2 nprime = {-l.n.y, l.n.x};
    const double alpha = dot(nprime, l.m - *p);
    if (jac) {
      jac[k][0][0] = cols[k].x * alpha;
      jac[k][0][1] = cols[k].x;
      jac[k][1][0] = cols[k].y * alpha;
      jac[k][1][1] = cols[k].y;
    }
    // Scalar variance of alpha * dtheta + drho.
    const double v = alpha * alpha * l.cov[0][0] + 2.0 * alpha * l.cov[0][1] + l.cov[1][1];
    cxx += cols[k].x * cols[k].x * v;
    cxy += cols[k].x * cols[k].y * v;
    cyy += cols[k].y * cols[k].y * v;
  }
  cov[0] = cxx;
  cov[1] = cxy;
  cov[2] = cyy;
  return std::isfinite(p->x) && std::isfinite(p->y);
}

}  // namespace fidpose
