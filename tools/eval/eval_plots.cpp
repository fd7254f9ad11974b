// SPDX-License-Identifier: Apache-2.0
// The SVG plots of `fidpose eval`'s report (eval_report.hpp).

#include "tools/eval/eval_report.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include "tools/eval/svg_plot.hpp"

namespace fidpose::tools {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / M_PI;
/// The 0.95 quantile of the chi-square distribution with 2 degrees of freedom (= -2 ln 0.05).
constexpr double kChiSquare2Dof95 = 5.991464547107979;
constexpr int kPanelHeightPx = 220;

// An error panel over the frames: the ±2σ band of the propagated sigma about zero, and the error.
Plot errorPanel(const std::string& title, const std::string& y_label, const std::vector<double>& frames,
                const std::vector<double>& error, const std::vector<double>& sigma) {
  Plot p(title, "frame", y_label);
  p.height_px = kPanelHeightPx;
  std::vector<double> lo(sigma.size()), hi(sigma.size());
  for (std::size_t i = 0; i < sigma.size(); ++i) {
    lo[i] = -2.0 * sigma[i];
    hi[i] = 2.0 * sigma[i];
  }
  p.addBand(frames, lo, hi, "±2σ propagated");
  p.addLine(frames, error, "error (estimate − truth)");
  p.addReference(0.0);
  return p;
}

ReportPlot positionPlot(const std::vector<FrameResult>& frames) {
  std::vector<double> x;
  std::array<std::vector<double>, 3> error, sigma;
  for (const FrameResult& f : frames) {
    x.push_back(f.frame);
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      error[k].push_back(f.has_estimate ? f.errors.position_error_m[a] * 1e3 : kNaN);
      sigma[k].push_back(f.has_estimate && f.sigmas ? f.sigmas->position_m[a] * 1e3 : kNaN);
    }
  }
  std::vector<Plot> panels;
  const char* names[] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a) {
    panels.push_back(errorPanel(std::string("Position error ") + names[a] + " (frame C)",
                                std::string(names[a]) + " error [mm]", x, error[a], sigma[a]));
  }
  return {"position_error.svg", "Position error per axis over the frames, with ±2σ of the propagated sigma",
          stackPlots(panels)};
}

ReportPlot rotationPlot(const std::vector<FrameResult>& frames) {
  std::vector<double> x, angle, ru;
  std::array<std::vector<double>, 3> error, sigma;
  for (const FrameResult& f : frames) {
    x.push_back(f.frame);
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      error[k].push_back(f.has_estimate ? f.errors.euler_error_rad[a] * kDegPerRad : kNaN);
      sigma[k].push_back(f.has_estimate && f.sigmas ? f.sigmas->euler_rad[a] * kDegPerRad : kNaN);
    }
    angle.push_back(f.has_estimate ? f.errors.rotation_angle_rad * kDegPerRad : kNaN);
    ru.push_back(f.has_estimate ? f.rotation_sigma_rad * kDegPerRad : kNaN);
  }
  std::vector<Plot> panels;
  const char* names[] = {"roll (about x)", "pitch (about y)", "yaw (about z)"};
  const char* short_names[] = {"roll", "pitch", "yaw"};
  for (std::size_t a = 0; a < 3; ++a) {
    panels.push_back(errorPanel(std::string("Z-Y-X angle error, ") + names[a],
                                std::string(short_names[a]) + " error [deg]", x, error[a], sigma[a]));
  }
  Plot total("Total rotation angle between estimate and truth", "frame", "angle [deg]");
  total.height_px = kPanelHeightPx;
  total.y.include_zero = true;
  total.addLine(x, angle, "angle |log(R_est R_trueᵀ)|");
  total.addLine(x, ru, "RU = √tr Σ_rot (propagated)", "", true);
  panels.push_back(total);
  return {"rotation_error.svg",
          "Z-Y-X angle errors over the frames with ±2σ of the propagated sigma, and the total angle",
          stackPlots(panels)};
}

// RE and PE against one influencing parameter, two stacked panels.
ReportPlot influencePlot(const NamedSeries& parameter, const std::vector<NamedSeries>& quantities) {
  CorrelationEntry as_entry;
  as_entry.parameter = parameter.name;
  const std::string label = markdownParameterLabel(as_entry);
  const std::string unit = influenceParameterUnit(parameter.name);
  const std::string x_label = unit.empty() ? label : label + " [" + unit + "]";
  Plot re("Rotation error RE against " + label, x_label, "RE [deg]");
  re.height_px = kPanelHeightPx;
  re.y.include_zero = true;
  re.addScatter(parameter.values, quantities[0].values);
  Plot pe("Position error PE against " + label, x_label, "PE [mm]");
  pe.height_px = kPanelHeightPx;
  pe.y.include_zero = true;
  pe.addScatter(parameter.values, quantities[2].values);
  return {"influence_" + parameter.name + ".svg", "RE and PE against " + label, stackPlots({re, pe})};
}

// The 95 % ellipse of a 2x2 covariance about `centre`, as a closed polyline (x, y).
void ellipse(const Eigen::Matrix2d& cov, const Eigen::Vector2d& centre, std::vector<double>* xs,
             std::vector<double>* ys) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() >= 0.0)) return;
  const Eigen::Matrix2d axes = eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().asDiagonal();
  constexpr int kSteps = 120;
  for (int i = 0; i <= kSteps; ++i) {
    const double t = 2.0 * M_PI * static_cast<double>(i) / kSteps;
    const Eigen::Vector2d p =
        centre + std::sqrt(kChiSquare2Dof95) * axes * Eigen::Vector2d(std::cos(t), std::sin(t));
    xs->push_back(p.x());
    ys->push_back(p.y());
  }
}

// Position errors x against z (mm, estimate - truth) of a Monte Carlo frame with the ellipses.
ReportPlot monteCarloPlot(const MonteCarloFrame& m) {
  std::vector<double> ex, ez;
  Eigen::Matrix2d mean_cov = Eigen::Matrix2d::Zero();
  for (const ErrorSample& s : m.samples) {
    // The samples hold truth - estimate (DESIGN.md): negated, estimate - truth; the covariance is the same.
    ex.push_back(-s.error[0] * 1e3);
    ez.push_back(-s.error[2] * 1e3);
    Eigen::Matrix2d c;
    c << s.covariance(0, 0), s.covariance(0, 2), s.covariance(2, 0), s.covariance(2, 2);
    mean_cov += c * 1e6;
  }
  mean_cov /= static_cast<double>(m.samples.size());
  Plot p("Monte Carlo, frame " + std::to_string(m.frame) + ": position errors x against z", "x error [mm]",
         "z error [mm]");
  p.height_px = 420;
  std::vector<double> px, pz;
  ellipse(mean_cov, Eigen::Vector2d::Zero(), &px, &pz);
  p.addLine(px, pz, "95 % ellipse of the mean propagated covariance");
  if (m.consistency) {
    const Matrix6d& sc = m.consistency->sample_covariance;
    Eigen::Matrix2d c;
    c << sc(0, 0), sc(0, 2), sc(2, 0), sc(2, 2);
    const Eigen::Vector2d centre(-m.consistency->error_mean[0] * 1e3, -m.consistency->error_mean[2] * 1e3);
    std::vector<double> sx, sz;
    ellipse(c * 1e6, centre, &sx, &sz);
    p.addLine(sx, sz, "95 % ellipse of the actual scatter", "", true);
  }
  p.addScatter(ex, ez, "realisations");
  return {"monte_carlo_frame" + std::to_string(m.frame) + "_xz.svg",
          "Monte Carlo position errors (x, z) of frame " + std::to_string(m.frame) +
              " with the propagated and the actual 95 % ellipses",
          p.svg()};
}

}  // namespace

std::vector<ReportPlot> evalPlots(const EvalReportInput& in) {
  std::vector<ReportPlot> plots;
  plots.push_back(positionPlot(in.frames));
  plots.push_back(rotationPlot(in.frames));
  bool any_influence = false;
  for (const FrameResult& f : in.frames) any_influence = any_influence || (f.has_estimate && f.influence);
  if (any_influence) {
    const std::vector<NamedSeries> quantities = influenceQuantitySeries(in.frames);
    for (const NamedSeries& parameter : influenceParameterSeries(in.frames)) {
      plots.push_back(influencePlot(parameter, quantities));
    }
  }
  for (const MonteCarloFrame& m : in.monte_carlo) {
    if (m.samples.size() >= 2) {
      plots.push_back(monteCarloPlot(m));
      break;
    }
  }
  return plots;
}

}  // namespace fidpose::tools
