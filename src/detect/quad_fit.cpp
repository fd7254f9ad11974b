// SPDX-License-Identifier: Apache-2.0
#include "detect/quad_fit.hpp"

#include <cmath>

namespace fidpose {
namespace {

constexpr int kMaxVertices = 5;           // more than 4 already means "not a quad"
constexpr double kMaxCompactness = 40.0;  // perimeter^2 / area

double distanceToChord(const ContourPoint& p, const ContourPoint& a, const ContourPoint& b) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double len = std::sqrt(dx * dx + dy * dy);
  const double px = p.x - a.x;
  const double py = p.y - a.y;
  if (len < 1e-9) return std::sqrt(px * px + py * py);
  return std::fabs(px * dy - py * dx) / len;
}

// Douglas-Peucker on the open chain from index `from` to `to` (indices modulo n); appends the kept interior
// vertices in chain order. Each level of recursion keeps one vertex, and it stops once more than
// kMaxVertices are kept, so the depth is bounded.
bool simplifyChain(const ContourPoint* p, int n, int from, int to, double eps, int* kept, int* kept_count) {
  const int len = (to - from + n) % n;
  if (len < 2) return true;
  double best = -1.0;
  int best_i = -1;
  for (int k = 1; k < len; ++k) {
    const int i = (from + k) % n;
    const double d = distanceToChord(p[i], p[from], p[to]);
    if (d > best) {
      best = d;
      best_i = i;
    }
  }
  if (best <= eps) return true;
  if (!simplifyChain(p, n, from, best_i, eps, kept, kept_count)) return false;
  if (*kept_count >= kMaxVertices) return false;
  kept[(*kept_count)++] = best_i;
  return simplifyChain(p, n, best_i, to, eps, kept, kept_count);
}

// Total least squares line through contour points a..b (indices modulo n, inner part only): centroid and
// unit direction. False when too few points.
bool fitLine(const ContourPoint* p, int n, int a, int b, Point2* centre, Point2* dir) {
  const int len = (b - a + n) % n;
  const int trim = len / 8;
  const int first = a + trim;
  const int count = len - 2 * trim + 1;
  if (count < 3) return false;
  double sx = 0, sy = 0;
  for (int k = 0; k < count; ++k) {
    const ContourPoint& q = p[(first + k) % n];
    sx += q.x;
    sy += q.y;
  }
  const double mx = sx / count, my = sy / count;
  double sxx = 0, sxy = 0, syy = 0;
  for (int k = 0; k < count; ++k) {
    const ContourPoint& q = p[(first + k) % n];
    const double dx = q.x - mx, dy = q.y - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  // Principal direction of the 2x2 scatter matrix.
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  *centre = {mx, my};
  *dir = {std::cos(angle), std::sin(angle)};
  return true;
}

// Corners from lines fitted to the four sides of the contour (vertex indices kept[0..3] in order).
bool fitSideLines(const ContourPoint* p, int n, const int* kept, const Point2* vertices, Point2* out) {
  Point2 centre[4], dir[4];
  for (int i = 0; i < 4; ++i) {
    if (!fitLine(p, n, kept[i], kept[(i + 1) % 4], &centre[i], &dir[i])) return false;
  }
  for (int i = 0; i < 4; ++i) {
    const int prev = (i + 3) % 4;
    const double det = cross(dir[prev], dir[i]);
    if (std::fabs(det) < 1e-3) return false;
    const double t = cross(centre[i] - centre[prev], dir[i]) / det;
    out[i] = centre[prev] + t * dir[prev];
    // A corner far from its vertex (beyond a fifth of the shorter side at it) means a side was not
    // straight: keep the vertices.
    const Point2 d = out[i] - vertices[i];
    const Point2 s0 = vertices[i] - vertices[prev];
    const Point2 s1 = vertices[(i + 1) % 4] - vertices[i];
    const double limit = 0.2 * std::sqrt(std::min(dot(s0, s0), dot(s1, s1)));
    if (dot(d, d) > std::max(9.0, limit * limit)) return false;
  }
  return true;
}

}  // namespace

bool offsetQuad(const Point2 in[4], double distance_px, Point2 out[4]) {
  for (int i = 0; i < 4; ++i) {
    const Point2 prev = in[(i + 3) % 4];
    const Point2 cur = in[i];
    const Point2 next = in[(i + 1) % 4];
    const Point2 d0 = cur - prev;
    const Point2 d1 = next - cur;
    const double l0 = std::sqrt(dot(d0, d0));
    const double l1 = std::sqrt(dot(d1, d1));
    const double det = cross(d0, d1);
    if (l0 < 1e-9 || l1 < 1e-9 || std::fabs(det) < 1e-12) return false;
    // Outward normals of a clockwise (y-down) polygon: (dy, -dx). The new corner is where the two sides,
    // each moved along its normal, meet.
    const Point2 n0 = {d0.y / l0, -d0.x / l0};
    const Point2 n1 = {d1.y / l1, -d1.x / l1};
    const Point2 a0 = prev + distance_px * n0;
    const Point2 a1 = cur + distance_px * n1;
    const double t = cross(a1 - a0, d1) / det;
    out[i] = a0 + t * d0;
  }
  return true;
}

bool fitQuad(const ContourPoint* p, int n, const QuadFilter& filter, Quad* quad) {
  // Each step of an 8-connected contour is 1 or sqrt(2) long: bounds on the length from the count alone.
  if (n < 8 || n * 1.41421356237 < filter.min_perimeter_px || n > filter.max_perimeter_px) return false;
  // Contour length and enclosed area (shoelace over the pixel centres).
  double length = 0.0;
  double area2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const ContourPoint& a = p[i];
    const ContourPoint& b = p[(i + 1) % n];
    length += (a.x != b.x && a.y != b.y) ? 1.41421356237 : 1.0;
    area2 += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  if (length < filter.min_perimeter_px || length > filter.max_perimeter_px) return false;
  // A convex quad with sides no shorter than a quarter of the longest has perimeter^2 / area below 32
  // (a square: 16); ragged outlines (noise along a smooth gradient, textures) are far above.
  if (length * length > kMaxCompactness * 0.5 * std::fabs(area2)) return false;

  // Split the closed curve at two far-apart points.
  int ia = 0;
  double best = -1.0;
  for (int i = 0; i < n; ++i) {
    const double dx = p[i].x - p[0].x;
    const double dy = p[i].y - p[0].y;
    const double d = dx * dx + dy * dy;
    if (d > best) {
      best = d;
      ia = i;
    }
  }
  int ib = ia;
  best = -1.0;
  for (int i = 0; i < n; ++i) {
    const double dx = p[i].x - p[ia].x;
    const double dy = p[i].y - p[ia].y;
    const double d = dx * dx + dy * dy;
    if (d > best) {
      best = d;
      ib = i;
    }
  }
  if (ia == ib) return false;

  const double eps = filter.dp_epsilon_frac * length;
  int kept[kMaxVertices + 2];
  int kept_count = 0;
  kept[kept_count++] = ia;
  if (!simplifyChain(p, n, ia, ib, eps, kept, &kept_count)) return false;
  if (kept_count >= kMaxVertices) return false;
  kept[kept_count++] = ib;
  if (!simplifyChain(p, n, ib, ia, eps, kept, &kept_count)) return false;
  if (kept_count != 4) return false;

  Point2 c[4];
  for (int i = 0; i < 4; ++i) c[i] = {static_cast<double>(p[kept[i]].x), static_cast<double>(p[kept[i]].y)};
  // Convexity and orientation.
  double turn[4];
  for (int i = 0; i < 4; ++i) turn[i] = cross(c[(i + 1) % 4] - c[i], c[(i + 2) % 4] - c[(i + 1) % 4]);
  const bool all_pos = turn[0] > 0 && turn[1] > 0 && turn[2] > 0 && turn[3] > 0;
  const bool all_neg = turn[0] < 0 && turn[1] < 0 && turn[2] < 0 && turn[3] < 0;
  if (!all_pos && !all_neg) return false;
  // Better corners than the vertices: a least-squares line through the middle of each side's contour
  // points, intersected with its neighbours. Vertices are where the traced contour rounds a corner.
  Point2 fitted[4];
  if (fitSideLines(p, n, kept, c, fitted)) {
    for (int i = 0; i < 4; ++i) c[i] = fitted[i];
  }
  if (all_neg) {  // make it clockwise on screen (positive turns with y down)
    const Point2 t = c[1];
    c[1] = c[3];
    c[3] = t;
  }
  for (int i = 0; i < 4; ++i) {
    const Point2 e = c[(i + 1) % 4] - c[i];
    if (dot(e, e) < filter.min_side_px * filter.min_side_px) return false;
  }
  // Move each side half a pixel outwards: from border pixel centres to the region's edge.
  Point2 moved[4];
  if (!offsetQuad(c, 0.5, moved)) return false;
  double perimeter = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Point2 e = moved[(i + 1) % 4] - moved[i];
    perimeter += std::sqrt(dot(e, e));
    const Point2 m = moved[i];
    if (m.x < filter.min_border_px || m.y < filter.min_border_px ||
        m.x > filter.image_width - 1 - filter.min_border_px ||
        m.y > filter.image_height - 1 - filter.min_border_px) {
      return false;
    }
  }
  for (int i = 0; i < 4; ++i) quad->corners[i] = moved[i];
  quad->perimeter_px = perimeter;
  return true;
}

}  // namespace fidpose
