// SPDX-License-Identifier: Apache-2.0
// The CSV files of `fidpose eval`'s report (eval_report.hpp).

#include "tools/eval/eval_report.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "tools/eval/report_tables.hpp"

namespace fidpose::tools {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / M_PI;

// Axis names and the factor from SI (m, rad) to report units (mm, deg) of a 6-vector error.
constexpr const char* kAxes6[] = {"x", "y", "z", "rx", "ry", "rz"};
constexpr const char* kUnits6[] = {"mm", "mm", "mm", "deg", "deg", "deg"};
double toReportUnits(int axis, double value) { return value * (axis < 3 ? 1e3 : kDegPerRad); }

}  // namespace

std::string framesCsv(const std::vector<FrameResult>& frames) {
  std::vector<std::string> header{
      "frame",         "image",          "utime",           "pose_index",      "run",
      "has_estimate",  "failure",        "markers_visible", "markers_matched", "inliers",
      "err_x_mm",      "err_y_mm",       "err_z_mm",        "err_norm_mm",     "err_roll_deg",
      "err_pitch_deg", "err_yaw_deg",    "err_angle_deg",   "sigma_x_mm",      "sigma_y_mm",
      "sigma_z_mm",    "sigma_roll_deg", "sigma_pitch_deg", "sigma_yaw_deg",   "PU_mm",
      "RU_deg",        "nees",           "inside_95",       "cov_problem"};
  const std::vector<NamedSeries> parameters = influenceParameterSeries(frames);
  for (const NamedSeries& p : parameters) {
    const std::string unit = influenceParameterUnit(p.name);
    header.push_back(unit.empty() ? p.name : p.name + "_" + unit);
  }
  CsvWriter csv(header);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const FrameResult& f = frames[i];
    csv.integer(f.frame).text(f.image).integer(f.utime).integer(f.pose_index).integer(f.run);
    csv.integer(f.has_estimate ? 1 : 0).text(f.failure);
    csv.integer(f.markers_visible).integer(f.markers_matched).integer(f.inliers);
    const bool e = f.has_estimate;
    for (int a = 0; a < 3; ++a) csv.number(e ? f.errors.position_error_m[a] * 1e3 : kNaN);
    csv.number(e ? f.errors.position_error_norm_m * 1e3 : kNaN);
    for (int a = 0; a < 3; ++a) csv.number(e ? f.errors.euler_error_rad[a] * kDegPerRad : kNaN);
    csv.number(e ? f.errors.rotation_angle_rad * kDegPerRad : kNaN);
    const bool s = e && f.sigmas.has_value();
    for (int a = 0; a < 3; ++a) csv.number(s ? f.sigmas->position_m[a] * 1e3 : kNaN);
    for (int a = 0; a < 3; ++a) csv.number(s ? f.sigmas->euler_rad[a] * kDegPerRad : kNaN);
    csv.number(e ? f.position_sigma_m * 1e3 : kNaN).number(e ? f.rotation_sigma_rad * kDegPerRad : kNaN);
    csv.number(e && f.check.nees ? *f.check.nees : kNaN);
    if (e && f.check.inside_95_ellipsoid) {
      csv.integer(*f.check.inside_95_ellipsoid ? 1 : 0);
    } else {
      csv.empty();
    }
    csv.text(f.covariance_problem);
    for (const NamedSeries& p : parameters) csv.number(p.values[i]);
    csv.endRow();
  }
  return csv.str();
}

std::string monteCarloCsv(const std::vector<MonteCarloFrame>& monte_carlo) {
  CsvWriter csv({"frame", "realisations", "estimated", "axis", "unit", "bias", "std", "rms", "mean_sigma",
                 "std_over_sigma", "coverage_95", "mean_nees", "inside_95_ellipsoid", "seconds"});
  for (const MonteCarloFrame& m : monte_carlo) {
    const std::optional<ConsistencySummary>& c = m.consistency;
    for (int a = 0; a < 6; ++a) {
      csv.integer(m.frame).integer(m.realisations).integer(m.estimated).text(kAxes6[a]).text(kUnits6[a]);
      if (c) {
        // The samples' errors are truth - estimate (DESIGN.md); the report's bias is estimate - truth.
        csv.number(toReportUnits(a, -c->error_mean[a]))
            .number(toReportUnits(a, c->error_std[a]))
            .number(toReportUnits(a, c->error_rms[a]))
            .number(toReportUnits(a, c->mean_sigma[a]))
            .number(c->std_over_mean_sigma[a])
            .number(c->interval_coverage_95[a])
            .number(c->mean_nees)
            .number(c->fraction_inside_95);
      } else {
        for (int k = 0; k < 8; ++k) csv.empty();
      }
      csv.number(m.seconds).endRow();
    }
  }
  return csv.str();
}

std::string repeatabilityCsv(const RepeatabilityResult& repeatability) {
  CsvWriter csv({"pose_index", "n", "AP_P_mm", "AP_x_mm", "AP_y_mm", "AP_z_mm", "AP_a_deg", "AP_b_deg",
                 "AP_c_deg", "RP_l_mm", "RP_a_deg", "RP_b_deg", "RP_c_deg", "range_x_mm", "range_y_mm",
                 "range_z_mm", "range_roll_deg", "range_pitch_deg", "range_yaw_deg"});
  // Poses of either kind, in pose order: ISO figures need two estimates, ranges two runs of every pose.
  std::map<int, std::pair<const Iso9283Pose*, const Vector6d*>> rows;
  for (const IsoPoseResult& p : repeatability.poses) rows[p.pose_index].first = &p.iso;
  if (repeatability.runs) {
    const std::vector<Vector6d>& ranges = repeatability.runs->range_by_pose;
    for (std::size_t i = 0; i < ranges.size() && i < repeatability.run_pose_indices.size(); ++i) {
      rows[repeatability.run_pose_indices[i]].second = &ranges[i];
    }
  }
  for (const auto& [pose, row] : rows) {
    csv.integer(pose);
    if (const Iso9283Pose* iso = row.first) {
      csv.integer(static_cast<long long>(iso->count)).number(iso->ap_p_m * 1e3);
      for (int a = 0; a < 3; ++a) csv.number(iso->ap_xyz_m[a] * 1e3);
      for (int a = 0; a < 3; ++a) csv.number(iso->ap_abc_rad[a] * kDegPerRad);
      csv.number(iso->rp_l_m * 1e3);
      for (int a = 0; a < 3; ++a) csv.number(iso->rp_abc_rad[a] * kDegPerRad);
    } else {
      for (int k = 0; k < 12; ++k) csv.empty();
    }
    for (int a = 0; a < 6; ++a) csv.number(row.second ? toReportUnits(a, (*row.second)[a]) : kNaN);
    csv.endRow();
  }
  return csv.str();
}

}  // namespace fidpose::tools
