// SPDX-License-Identifier: Apache-2.0
#include "detect/side_frame.hpp"

#include <cmath>

namespace fidpose {

bool makeSideFrame(const UndistortionMap& map, Point2 p_m, SideFrame* frame) {
  SideFrame f;
  f.p_m = p_m;
  if (!map.undistort(p_m, &f.x_m)) return false;
  Point2 px;
  if (!map.distort(f.x_m, &px, f.A)) return false;
  const double det = f.A[0][0] * f.A[1][1] - f.A[0][1] * f.A[1][0];
  const double scale =
      std::fabs(f.A[0][0]) + std::fabs(f.A[1][1]) + std::fabs(f.A[0][1]) + std::fabs(f.A[1][0]);
  if (!std::isfinite(det) || !(std::fabs(det) > 1e-9 * scale * scale)) return false;
  f.A_inv[0][0] = f.A[1][1] / det;
  f.A_inv[0][1] = -f.A[0][1] / det;
  f.A_inv[1][0] = -f.A[1][0] / det;
  f.A_inv[1][1] = f.A[0][0] / det;
  *frame = f;
  return true;
}

bool intersectInFrames(const UndistortionMap& map, const EdgeLine& l0, const SideFrame& f0,
                       const EdgeLine& l1, const SideFrame& f1, Point2* p, double cov[3],
                       double jac[2][2][2]) {
  // Line k is n_k . (r_k(x) - m_k) = 0, i.e. g_k . x = h_k with g_k = A_k^T n_k and
  // h_k = g_k . x_m,k + n_k . (m_k - p_m,k): two linear equations in the normalised plane.
  const EdgeLine* lines[2] = {&l0, &l1};
  const SideFrame* frames[2] = {&f0, &f1};
  Point2 g[2];
  double h[2];
  for (int k = 0; k < 2; ++k) {
    const EdgeLine& l = *lines[k];
    const SideFrame& f = *frames[k];
    g[k] = {f.A[0][0] * l.n.x + f.A[1][0] * l.n.y, f.A[0][1] * l.n.x + f.A[1][1] * l.n.y};
    h[k] = dot(g[k], f.x_m) + dot(l.n, l.m - f.p_m);
  }
  const double det = g[0].x * g[1].y - g[0].y * g[1].x;
  const double norms = std::sqrt(dot(g[0], g[0]) * dot(g[1], g[1]));
  if (!(std::fabs(det) > 1e-6 * norms)) return false;
  // G^-1 e_0 and G^-1 e_1, with rows g_0, g_1.
  const Point2 cols[2] = {{g[1].y / det, -g[1].x / det}, {-g[0].y / det, g[0].x / det}};
  const Point2 x = h[0] * cols[0] + h[1] * cols[1];
  double J[2][2];
  if (!map.distort(x, p, J)) return false;
  // Perturbing line k by (dtheta, drho) changes its equation at x by (n'_k . (m_k - r_k(x))) dtheta + drho,
  // n' = R(90) n, as in intersectEdges with the frame's point of x in place of x; then through the
  // projection.
  double cxx = 0, cxy = 0, cyy = 0;
  for (int k = 0; k < 2; ++k) {
    const EdgeLine& l = *lines[k];
    const Point2 nprime = {-l.n.y, l.n.x};
    const double alpha = dot(nprime, l.m - frames[k]->fromNormalized(x));
    const Point2 c = {J[0][0] * cols[k].x + J[0][1] * cols[k].y, J[1][0] * cols[k].x + J[1][1] * cols[k].y};
    jac[k][0][0] = c.x * alpha;
    jac[k][0][1] = c.x;
    jac[k][1][0] = c.y * alpha;
    jac[k][1][1] = c.y;
    const double v = alpha * alpha * l.cov[0][0] + 2.0 * alpha * l.cov[0][1] + l.cov[1][1];
    cxx += c.x * c.x * v;
    cxy += c.x * c.y * v;
    cyy += c.y * c.y * v;
  }
  cov[0] = cxx;
  cov[1] = cxy;
  cov[2] = cyy;
  return std::isfinite(p->x) && std::isfinite(p->y) && std::isfinite(cxx + cxy + cyy);
}

}  // namespace fidpose
