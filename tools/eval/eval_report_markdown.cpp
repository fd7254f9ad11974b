// SPDX-License-Identifier: Apache-2.0
// The Markdown page of `fidpose eval`'s report (eval_report.hpp).

#include "tools/eval/eval_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "tools/eval/report_tables.hpp"

namespace fidpose::tools {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr const char* kNotAvailable = "n/a";

std::string sig(double v) { return formatSignificant(v, 3); }
std::string pct(double fraction) { return formatFixed(100.0 * fraction, 1) + " %"; }
std::string code(const std::string& text) { return "`" + (text.empty() ? std::string("-") : text) + "`"; }

// The unit factor of axis a of a 6-vector [x y z (m); rx ry rz (rad)] to mm / deg.
double unitFactor(int a) { return a < 3 ? 1e3 : kDegPerRad; }

void statsRow(MarkdownTable& t, const std::string& name, const std::string& unit,
              const std::optional<AxisStats>& s, const std::optional<double>& mean_sigma) {
  if (!s) {
    t.addRow({name, unit, "0", kNotAvailable, kNotAvailable, kNotAvailable, kNotAvailable,
              mean_sigma ? sig(*mean_sigma) : kNotAvailable});
    return;
  }
  t.addRow({name, unit, std::to_string(s->count), sig(s->mean), s->std_dev ? sig(*s->std_dev) : kNotAvailable,
            sig(s->rms), sig(s->max_abs), mean_sigma ? sig(*mean_sigma) : kNotAvailable});
}

// Mean of a per-frame value over the frames with an estimate; empty when there is none.
template <typename Value>
std::optional<double> meanOverEstimates(const std::vector<FrameResult>& frames, Value value) {
  double sum = 0.0;
  int n = 0;
  for (const FrameResult& f : frames) {
    if (!f.has_estimate || !std::isfinite(value(f))) continue;  // NaN: a flagged covariance's sigma
    sum += value(f);
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

void summarySection(std::ostream& out, const EvalReportInput& in) {
  const SequenceSummary& s = in.summary;
  out << "## Summary\n\n";
  out << "Frames evaluated: " << s.frames << "; with a pose estimate: " << s.estimated << ".";
  std::map<std::string, int> failures;
  for (const FrameResult& f : in.frames) {
    if (!f.has_estimate) ++failures[f.failure.empty() ? "no pose" : f.failure];
  }
  if (!failures.empty()) {
    out << " Without an estimate:";
    bool first = true;
    for (const auto& [reason, n] : failures) {
      out << (first ? " " : "; ") << reason << " (" << n << ")";
      first = false;
    }
    out << ".";
  }
  out << "\n\n";
  if (const std::string flagged = flaggedCovarianceLine(in.frames, 20); !flagged.empty()) {
    out << "**Unusable covariances**: " << flagged
        << ". Their errors are in the statistics; frames.csv names each in its cov_problem column.\n\n";
  }
  if (s.estimated == 0) {
    out << "No frame has a pose estimate: no error statistics.\n\n";
    return;
  }
  MarkdownTable t({"error", "unit", "n", "mean", "std", "RMS", "max |e|", "mean propagated σ"});
  const char* pos[] = {"position x", "position y", "position z"};
  const char* rot[] = {"roll (about x)", "pitch (about y)", "yaw (about z)"};
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& sp = s.sigma_position_mm[a];
    statsRow(t, pos[a], "mm", s.position_mm[a], sp ? std::optional<double>(sp->mean) : std::nullopt);
  }
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& sr = s.sigma_rotation_deg[a];
    statsRow(t, rot[a], "deg", s.rotation_deg[a], sr ? std::optional<double>(sr->mean) : std::nullopt);
  }
  statsRow(t, "|position| (PE)", "mm", s.position_norm_mm,
           meanOverEstimates(in.frames, [](const FrameResult& f) { return f.position_sigma_m * 1e3; }));
  statsRow(
      t, "total angle (RE)", "deg", s.rotation_angle_deg,
      meanOverEstimates(in.frames, [](const FrameResult& f) { return f.rotation_sigma_rad * kDegPerRad; }));
  out << t.str() << "\n";
  out << "Errors are estimate − truth of T_C_T in the camera frame C; angles Z-Y-X. The σ of |position| and "
         "of the total angle is PU = √tr Σ_pos and RU = √tr Σ_rot.\n\n";
}

// Per-axis consistency figures, axes in DESIGN.md's covariance convention.
std::string consistencyTable(const ConsistencySummary& c) {
  MarkdownTable t({"axis", "unit", "bias (est − true)", "actual std", "RMS", "mean σ", "std / mean σ",
                   "RMS / RMS σ", "95 % coverage"});
  const char* axes[] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int a = 0; a < 6; ++a) {
    const double k = unitFactor(a);
    t.addRow({axes[a], a < 3 ? "mm" : "deg", sig(-c.error_mean[a] * k), sig(c.error_std[a] * k),
              sig(c.error_rms[a] * k), sig(c.mean_sigma[a] * k), formatFixed(c.std_over_mean_sigma[a], 2),
              formatFixed(c.rms_over_rms_sigma[a], 2), pct(c.interval_coverage_95[a])});
  }
  return t.str();
}

std::string neesSentence(const ConsistencySummary& c, const char* what) {
  if (c.nees_count == 0 || !std::isfinite(c.mean_nees)) return "No usable covariance: no NEES.";
  std::ostringstream s;
  s << "Mean NEES " << formatFixed(c.mean_nees, 2) << " over " << c.nees_count << " " << what
    << " (6 for an honest estimator); inside the 95 % ellipsoid: " << pct(c.fraction_inside_95)
    << " (95 % when honest).";
  return s.str();
}

void consistencySection(std::ostream& out, const EvalReportInput& in) {
  out << "## Consistency over the sequence\n\n";
  if (!in.summary.consistency) {
    out << "No consistency figures: fewer than two frames with an estimate.\n\n";
    return;
  }
  const ConsistencySummary& c = *in.summary.consistency;
  out << neesSentence(c, "frames") << "\n\n" << consistencyTable(c) << "\n";
  out << "Axes as the covariance's: x, y, z position and rx, ry, rz the rotation vector, both in C. Over a "
         "sequence the bias and std mix frames of different geometry; the Monte Carlo below isolates "
         "one.\n\n";
}

void noiseModelSection(std::ostream& out, const EvalReportInput& in) {
  out << "## Noise model\n\n" << noiseModelText(noiseModelSummary(in.frames), true) << "\n";
}

void monteCarloSection(std::ostream& out, const EvalReportInput& in) {
  out << "## Monte Carlo\n\n";
  if (in.monte_carlo.empty()) {
    out << "No Monte Carlo was run.\n\n";
    return;
  }
  MarkdownTable t({"frame", "realisations", "estimates", "mean NEES", "inside 95 % ellipsoid", "time [s]"});
  for (const MonteCarloFrame& m : in.monte_carlo) {
    const bool nees =
        m.consistency && m.consistency->nees_count > 0 && std::isfinite(m.consistency->mean_nees);
    t.addRow({std::to_string(m.frame), std::to_string(m.realisations), std::to_string(m.estimated),
              nees ? formatFixed(m.consistency->mean_nees, 2) : kNotAvailable,
              nees ? pct(m.consistency->fraction_inside_95) : kNotAvailable, formatFixed(m.seconds, 1)});
  }
  out << "Each frame re-rendered with independent sensor noise and run through the whole pipeline; the "
         "actual dispersion of its estimates against the sigma the pipeline propagated.\n\n"
      << t.str() << "\n";
  for (const MonteCarloFrame& m : in.monte_carlo) {
    out << "### Monte Carlo frame " << m.frame << "\n\n";
    if (!m.consistency) {
      out << "Fewer than two estimates (" << m.estimated << " of " << m.realisations
          << "): no statistics.\n\n";
      continue;
    }
    out << neesSentence(*m.consistency, "estimates") << "\n\n" << consistencyTable(*m.consistency) << "\n";
  }
}

void isoSection(std::ostream& out, const EvalReportInput& in) {
  const RepeatabilityResult& r = in.repeatability;
  out << "## ISO 9283 pose accuracy and repeatability\n\n";
  if (r.poses.empty()) {
    out << "No ISO 9283 figures: no nominal pose has two estimates (not a pose table?).\n\n";
  } else {
    MarkdownTable t({"pose", "n", "AP_P [mm]", "AP_x [mm]", "AP_y [mm]", "AP_z [mm]", "AP_a [deg]",
                     "AP_b [deg]", "AP_c [deg]", "RP_l [mm]", "RP_a [deg]", "RP_b [deg]", "RP_c [deg]"});
    const IsoPoseResult* worst_ap = &r.poses.front();
    const IsoPoseResult* worst_rp = &r.poses.front();
    for (const IsoPoseResult& p : r.poses) {
      std::vector<std::string> cells{std::to_string(p.pose_index), std::to_string(p.iso.count),
                                     sig(p.iso.ap_p_m * 1e3)};
      for (int a = 0; a < 3; ++a) cells.push_back(sig(p.iso.ap_xyz_m[a] * 1e3));
      for (int a = 0; a < 3; ++a) cells.push_back(sig(p.iso.ap_abc_rad[a] * kDegPerRad));
      cells.push_back(sig(p.iso.rp_l_m * 1e3));
      for (int a = 0; a < 3; ++a) cells.push_back(sig(p.iso.rp_abc_rad[a] * kDegPerRad));
      t.addRow(cells);
      if (p.iso.ap_p_m > worst_ap->iso.ap_p_m) worst_ap = &p;
      if (p.iso.rp_l_m > worst_rp->iso.rp_l_m) worst_rp = &p;
    }
    out << "Per nominal pose, the frames of all runs together; positions in C, angles a, b, c = roll, "
           "pitch, yaw (Z-Y-X).\n\n"
        << t.str() << "\n";
    out << "Worst AP_P: " << sig(worst_ap->iso.ap_p_m * 1e3) << " mm (pose " << worst_ap->pose_index
        << "). Worst RP_l: " << sig(worst_rp->iso.rp_l_m * 1e3) << " mm (pose " << worst_rp->pose_index
        << ").\n\n";
  }
  out << "### Run-to-run repeatability\n\n";
  if (!r.runs) {
    out << "Not available: needs every pose estimated in at least two runs.\n\n";
    return;
  }
  MarkdownTable t({"axis", "unit", "worst range", "pose"});
  const char* axes[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (std::size_t a = 0; a < 6; ++a) {
    const std::size_t at = r.runs->worst_pose[a];
    const std::string pose = at < r.run_pose_indices.size() ? std::to_string(r.run_pose_indices[at]) : "?";
    t.addRow({axes[a], a < 3 ? "mm" : "deg",
              sig(r.runs->worst[static_cast<int>(a)] * unitFactor(static_cast<int>(a))), pose});
  }
  out << "As the Stewart-platform paper's Table 3: per pose, max − min over the runs of the run's mean "
         "error; the worst pose per axis.\n\n"
      << t.str() << "\n";
}

void correlationSection(std::ostream& out, const EvalReportInput& in) {
  out << "## Influencing parameters and correlations\n\n";
  int with_influence = 0;
  for (const FrameResult& f : in.frames) with_influence += f.has_estimate && f.influence ? 1 : 0;
  const std::optional<std::vector<CorrelationRow>> rows = influenceCorrelations(in.frames);
  bool any_r = false;
  std::size_t min_pairs = std::numeric_limits<std::size_t>::max(), max_pairs = 0;
  if (rows) {
    for (const CorrelationRow& row : *rows) {
      for (const CorrelationEntry& e : row.entries) {
        if (!e.r) continue;
        any_r = true;
        min_pairs = std::min(min_pairs, e.pairs);
        max_pairs = std::max(max_pairs, e.pairs);
      }
    }
  }
  if (!any_r) {
    out << "No correlation table: " << with_influence
        << " frames have influencing parameters (at least three with varying values are needed).\n\n";
    return;
  }
  out << "Pearson's r of each quantity with each parameter or its inverse (the larger |r| kept), sorted by "
         "|r|, laid out as the spacecraft marker-mapping paper's table; over "
      << (min_pairs == max_pairs ? std::to_string(min_pairs)
                                 : std::to_string(min_pairs) + " to " + std::to_string(max_pairs))
      << " frames.\n\n"
      << correlationMarkdown(*rows) << "\n";
  out << "RE: total rotation angle error; RU: rotation uncertainty √tr Σ_rot; PE: |position error|; PU: "
         "position uncertainty √tr Σ_pos.\n\n";
}

void plotsSection(std::ostream& out, const EvalReportInput& in, const std::vector<ReportPlot>& plots) {
  out << "## Plots\n\n";
  bool influence = false, monte_carlo = false;
  for (const ReportPlot& p : plots) {
    influence = influence || p.file.rfind("influence_", 0) == 0;
    monte_carlo = monte_carlo || p.file.rfind("monte_carlo", 0) == 0;
    out << "![" << p.caption << "](plots/" << p.file << ")\n\n";
  }
  if (in.summary.estimated == 0) out << "No estimates: the error plots are empty.\n\n";
  if (!influence) out << "No influence scatter plots: no frame has influencing parameters.\n\n";
  if (!monte_carlo) out << "No Monte Carlo scatter plot: no Monte Carlo frame with two estimates.\n\n";
}

void definitionsSection(std::ostream& out) {
  out << "## Definitions\n\n"
         "- **Errors**: estimate − truth of the target's pose T_C_T, in the camera frame C; positions in mm, "
         "rotations as Z-Y-X angles (roll about x, pitch about y, yaw about z) in degrees, each wrapped to "
         "±180°. The total angle is |log(R_est R_trueᵀ)|.\n"
         "- **Propagated σ**: from the 6×6 covariance the pipeline reported with each pose (order x, y, z, "
         "rx, ry, rz; DESIGN.md), carried to the Z-Y-X angles to first order.\n"
         "- **NEES**: eᵀ Σ⁻¹ e of the 6-vector error under its covariance; its mean is 6 for an honest "
         "estimator, larger when the covariance is optimistic.\n"
         "- **95 % coverage**: the fraction of errors inside the 95 % ellipsoid (χ², 6 dof) or, per axis, "
         "within ±1.96 σ; 95 % when the covariance is honest.\n"
         "- **std / σ**: the actual dispersion over the mean propagated sigma; 1 when honest.\n"
         "- **ISO 9283**: AP = barycentre of the attained poses − commanded (truth) pose; RP_l = l̄ + 3 S_l, "
         "RP_a,b,c = 3 S of the angles.\n"
         "- **Influencing parameters** (per frame, over the corners the pose used): α mean angle between "
         "projection line and marker normal, β between optical axis and marker normal, α2 / α3 between the "
         "rotational / translational velocity and the projection line, LongZ and TransvX the extents along "
         "z_C and x_C, DistBar the mean distance from the barycentre, Npoints the number of points, DistBC "
         "the camera–barycentre distance.\n\n";
}

}  // namespace

std::string evalReportMarkdown(const EvalReportInput& in, const std::vector<ReportPlot>& plots) {
  std::ostringstream out;
  out << "# fidpose eval: " << (in.scene_name.empty() ? std::string("(unnamed scene)") : in.scene_name)
      << "\n\n";
  out << "- Target: " << code(in.target_name) << "\n- Truth: " << code(in.truth_path)
      << "\n- Pose log: " << code(in.log_path) << "\n- Files: frames.csv, monte_carlo.csv, correlations.csv, "
      << "repeatability.csv, plots/\n\n";
  summarySection(out, in);
  consistencySection(out, in);
  noiseModelSection(out, in);
  monteCarloSection(out, in);
  isoSection(out, in);
  correlationSection(out, in);
  plotsSection(out, in, plots);
  definitionsSection(out);
  return out.str();
}

}  // namespace fidpose::tools
