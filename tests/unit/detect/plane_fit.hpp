// SPDX-License-Identifier: Apache-2.0
#pragma once
// The residuals of a planar board fit on real photographs, where there is no rendered truth: markers of
// one size on one flat sheet are the images of squares under a single homography. Each marker i has an
// unknown centre c_i and turn theta_i on the sheet (its side the unit of length; or a size s_i of its
// own), and its corner k is H (c_i + s_i R(theta_i) u_k), u_k the unit square's corners in the detector's
// order. Gauss-Newton over H (8 parameters) and the markers' 3 each, on the corners with the lens distortion
// taken out. The residuals then hold the corner noise and whatever the model leaves out (the sheet's
// flatness, the print, the calibration): what the reported corner sigma must cover.

#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace fidpose::test {

/// What the fit left.
struct PlaneFit {
  int markers = 0;
  int parameters = 0;            ///< fitted parameters the data determine (the sheet frame's gauge left out)
  double rms_px = 0.0;           ///< per-axis RMS residual, corrected for the parameters fitted
  std::vector<double> residual;  ///< per corner coordinate, pixels
  bool converged = false;
};

/// Fits `corners` (per marker its 4 corners, x y, in undistorted pixels; the detector's order: top-left,
/// top-right, bottom-right, bottom-left as printed). With `free_size` each marker also has its own size
/// (markers printed at different sizes on one sheet); otherwise all are one size.
inline PlaneFit fitPlanarBoard(const std::vector<Eigen::Matrix<double, 4, 2>>& corners, bool free_size) {
  PlaneFit out;
  const int n = static_cast<int>(corners.size());
  if (n < 3) return out;
  const double u[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};  // y down, as printed
  // Start: H from the first marker's corners (unit square -> image), the others placed through H^-1.
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double x = u[k][0], y = u[k][1], X = corners[0](k, 0), Y = corners[0](k, 1);
    A.row(2 * k) << x, y, 1, 0, 0, 0, -x * X, -y * X;
    A.row(2 * k + 1) << 0, 0, 0, x, y, 1, -x * Y, -y * Y;
    b(2 * k) = X;
    b(2 * k + 1) = Y;
  }
  const Eigen::Matrix<double, 8, 1> h0 = A.colPivHouseholderQr().solve(b);
  const int per = free_size ? 4 : 3;  // centre, turn[, size] per marker
  Eigen::VectorXd p(8 + per * n);
  p.head<8>() = h0;
  Eigen::Matrix3d H;
  H << h0(0), h0(1), h0(2), h0(3), h0(4), h0(5), h0(6), h0(7), 1.0;
  const Eigen::Matrix3d Hinv = H.inverse();
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d q[4];
    for (int k = 0; k < 4; ++k) {
      q[k] = Hinv * Eigen::Vector3d(corners[static_cast<std::size_t>(i)](k, 0),
                                    corners[static_cast<std::size_t>(i)](k, 1), 1.0);
      q[k] /= q[k].z();
    }
    const Eigen::Vector3d c = 0.25 * (q[0] + q[1] + q[2] + q[3]);
    const Eigen::Vector3d e = 0.5 * (q[1] + q[2]) - 0.5 * (q[0] + q[3]);  // +x of the marker
    p(8 + per * i) = c.x();
    p(8 + per * i + 1) = c.y();
    p(8 + per * i + 2) = std::atan2(e.y(), e.x());
    if (free_size) p(8 + per * i + 3) = std::sqrt(e.x() * e.x() + e.y() * e.y());
  }
  const int m = 8 * n;
  const auto residuals = [&](const Eigen::VectorXd& v, Eigen::VectorXd* r) {
    Eigen::Matrix3d h;
    h << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), 1.0;
    r->resize(m);
    for (int i = 0; i < n; ++i) {
      const double cx = v(8 + per * i), cy = v(8 + per * i + 1), th = v(8 + per * i + 2);
      const double size = free_size ? v(8 + per * i + 3) : 1.0;
      const double ct = size * std::cos(th), st = size * std::sin(th);
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d s(cx + ct * u[k][0] - st * u[k][1], cy + st * u[k][0] + ct * u[k][1], 1.0);
        const Eigen::Vector3d w = h * s;
        (*r)(8 * i + 2 * k) = w.x() / w.z() - corners[static_cast<std::size_t>(i)](k, 0);
        (*r)(8 * i + 2 * k + 1) = w.y() / w.z() - corners[static_cast<std::size_t>(i)](k, 1);
      }
    }
  };
  Eigen::VectorXd r;
  residuals(p, &r);
  double lambda = 1e-3;
  for (int it = 0; it < 200; ++it) {
    Eigen::MatrixXd J(m, p.size());
    for (int j = 0; j < p.size(); ++j) {
      const double step = 1e-7 * std::max(1.0, std::fabs(p(j)));
      Eigen::VectorXd pp = p, pm = p, rp, rm;
      pp(j) += step;
      pm(j) -= step;
      residuals(pp, &rp);
      residuals(pm, &rm);
      J.col(j) = (rp - rm) / (2 * step);
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd damped = JtJ;
      damped.diagonal() += lambda * JtJ.diagonal();
      const Eigen::VectorXd dp = damped.ldlt().solve(-g);
      Eigen::VectorXd trial = p + dp, rt;
      residuals(trial, &rt);
      if (rt.allFinite() && rt.squaredNorm() < r.squaredNorm()) {
        const double gain = r.squaredNorm() - rt.squaredNorm();
        p = trial;
        r = rt;
        lambda = std::max(lambda * 0.1, 1e-12);
        improved = gain > 1e-14 * (1.0 + r.squaredNorm());
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) {
      out.converged = true;
      break;
    }
  }
  out.markers = n;
  // The sheet's own frame is free: a similarity of it (a shift, a turn and, with free sizes, a scale) moved
  // into H leaves every corner where it is, so those are not parameters the data pay for.
  out.parameters = 8 + per * n - (free_size ? 4 : 3);
  out.residual.assign(r.data(), r.data() + r.size());
  out.rms_px = std::sqrt(r.squaredNorm() / (m - out.parameters));
  return out;
}

}  // namespace fidpose::test
