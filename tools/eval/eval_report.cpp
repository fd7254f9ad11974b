// SPDX-License-Identifier: Apache-2.0
#include "tools/eval/eval_report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/output_dir.hpp"
#include "tools/eval/report_tables.hpp"

namespace fidpose::tools {

namespace {

// "a" when both ends print the same, else "a to b".
std::string span(const std::string& lo, const std::string& hi) { return lo == hi ? lo : lo + " to " + hi; }

// The first `count` entries of a row with r, as "1/alpha 0.54, beta -0.50".
std::string topEntries(const CorrelationRow& row, std::size_t count) {
  std::string out;
  std::size_t n = 0;
  for (const CorrelationEntry& e : row.entries) {
    if (!e.r || n == count) break;
    out += (n == 0 ? "" : ", ") + e.label() + " " + formatFixed(*e.r, 2);
    ++n;
  }
  return n == 0 ? "n/a" : out;
}

}  // namespace

NoiseModelSummary noiseModelSummary(const std::vector<FrameResult>& frames) {
  NoiseModelSummary s;
  std::vector<double> factors;
  for (const FrameResult& f : frames) {
    if (!f.has_estimate) continue;
    ++s.estimates;
    if (!std::isfinite(f.tone_gamma) || !std::isfinite(f.variance_factor)) continue;
    ++s.recorded;
    if (std::find(s.tone_gammas.begin(), s.tone_gammas.end(), f.tone_gamma) == s.tone_gammas.end())
      s.tone_gammas.push_back(f.tone_gamma);
    if (f.variance_factor > 1.0) factors.push_back(f.variance_factor);
  }
  std::sort(s.tone_gammas.begin(), s.tone_gammas.end());
  s.scaled = static_cast<int>(factors.size());
  if (!factors.empty()) {
    std::sort(factors.begin(), factors.end());
    const std::size_t mid = factors.size() / 2;
    s.median_factor = factors.size() % 2 == 1 ? factors[mid] : 0.5 * (factors[mid - 1] + factors[mid]);
    s.max_factor = factors.back();
  }
  return s;
}

std::string noiseModelText(const NoiseModelSummary& s, bool markdown) {
  std::ostringstream out;
  if (s.recorded == 0) {
    out << (markdown ? "The pipeline's poses do not record the noise model behind their covariance (a log "
                       "written before it was recorded, or none has an estimate)."
                     : "noise model: not recorded in the poses");
    return out.str();
  }
  std::string gammas;
  for (std::size_t i = 0; i < s.tone_gammas.size(); ++i)
    gammas += (i == 0 ? "" : ", ") + formatSignificant(s.tone_gammas[i], 3);
  const bool linear = s.tone_gammas.size() == 1 && s.tone_gammas[0] == 1.0;
  if (!markdown) {
    out << "noise model: corners from the edge fits' residuals (correlation-robust over 8 px stretches), "
           "tone curve gamma "
        << gammas << (linear ? " (grey levels taken as linear)" : "") << ", variance factor > 1 on "
        << s.scaled << " of " << s.recorded << " estimates";
    if (s.scaled > 0)
      out << " (median " << formatFixed(s.median_factor, 2) << ", largest " << formatFixed(s.max_factor, 2)
          << ")";
    if (s.recorded < s.estimates) out << "; not recorded on " << s.estimates - s.recorded;
    return out.str();
  }
  out << "Each corner's covariance comes from the straight-edge fits of its two sides: the fit's residual "
         "variance times its inverse normal matrix, scaled by a correlation-robust ratio over 8 px stretches "
         "of the edge (noise correlated by a demosaic, JPEG or a blur after the noise: the geometric mean of "
         "the cluster sandwich's ratio and a jackknife's over the stretches), the corner the intersection of "
         "the two lines; the pose's covariance is propagated from them "
         "(docs/imaging_chains.md).\n\n";
  out << "- **Tone curve**: the sides were fitted ";
  if (linear) {
    out << "in the grey levels as they are (tone_gamma 1: the camera's output taken as linear).\n";
  } else {
    out << "in linear intensity through the declared tone curve out = in^(1/gamma), gamma " << gammas
        << ".\n";
  }
  out << "- **A-posteriori variance factor**: ";
  if (s.scaled == 0) {
    out << "never applied: on every estimate the fit's chi-square test passed at 95 % (or the pose rests on "
           "one marker).\n";
  } else {
    out << "the fit's chi-square test failed at 95 % on " << s.scaled << " of " << s.recorded
        << " estimates, whose corner covariances were scaled by the markers' median chi-square over its "
           "expectation (median factor "
        << formatFixed(s.median_factor, 2) << ", largest " << formatFixed(s.max_factor, 2)
        << "): there the corners scattered more than their model says.\n";
  }
  out << "- **Edge shift**: where the pose rests on two square markers or more, one shift of every marker's "
         "sides along their normals (blur, sharpening and compression move them alike) was fitted with the "
         "pose, and the pose's covariance is its marginal over that shift.\n";
  if (s.recorded < s.estimates)
    out << "- Not recorded on " << s.estimates - s.recorded << " of " << s.estimates << " estimates.\n";
  return out.str();
}

std::string writeEvalReport(const EvalReportInput& in, const std::filesystem::path& dir) {
  // Every file inside the report's folder, each written whole (OutputDir).
  const OutputDir out(dir);
  const std::vector<ReportPlot> plots = evalPlots(in);
  for (const ReportPlot& p : plots) out.write("plots/" + p.file, p.svg);
  out.write("frames.csv", framesCsv(in.frames));
  out.write("monte_carlo.csv", monteCarloCsv(in.monte_carlo));
  const std::optional<std::vector<CorrelationRow>> rows = influenceCorrelations(in.frames);
  out.write("correlations.csv", correlationsCsv(rows ? *rows : std::vector<CorrelationRow>{}));
  out.write("repeatability.csv", repeatabilityCsv(in.repeatability));
  return out.write("report.md", evalReportMarkdown(in, plots)).string();
}

std::string evalSummaryText(const EvalReportInput& in, const std::string& report_path) {
  const SequenceSummary& s = in.summary;
  std::ostringstream out;
  out << "fidpose eval: scene '" << in.scene_name << "', target '" << in.target_name << "'\n";
  out << "frames " << s.frames << ", with a pose " << s.estimated << "\n";
  out << noiseModelText(noiseModelSummary(in.frames), false) << "\n";
  if (const std::string flagged = flaggedCovarianceLine(in.frames, 5); !flagged.empty())
    out << flagged << "\n";
  const auto rms = [](const std::optional<AxisStats>& a) {
    return a ? formatSignificant(a->rms, 3) : std::string("n/a");
  };
  out << "RMS position error [mm]:  x " << rms(s.position_mm[0]) << "  y " << rms(s.position_mm[1]) << "  z "
      << rms(s.position_mm[2]) << "\n";
  out << "RMS rotation error [deg]: roll " << rms(s.rotation_deg[0]) << "  pitch " << rms(s.rotation_deg[1])
      << "  yaw " << rms(s.rotation_deg[2]) << "  (total angle " << rms(s.rotation_angle_deg) << ")\n";
  if (s.consistency && s.consistency->nees_count > 0 && std::isfinite(s.consistency->mean_nees)) {
    out << "sequence: mean NEES " << formatFixed(s.consistency->mean_nees, 2)
        << " (6 when honest), inside 95 % "
        << "ellipsoid " << formatFixed(100.0 * s.consistency->fraction_inside_95, 1) << " %\n";
  } else {
    out << "sequence: no NEES (fewer than two estimates with a usable covariance)\n";
  }
  double cov_lo = INFINITY, cov_hi = -INFINITY, nees_lo = INFINITY, nees_hi = -INFINITY;
  double ratio_lo = INFINITY, ratio_hi = -INFINITY;
  int mc_frames = 0;
  for (const MonteCarloFrame& m : in.monte_carlo) {
    if (!m.consistency || m.consistency->nees_count == 0 || !std::isfinite(m.consistency->mean_nees))
      continue;
    const ConsistencySummary& c = *m.consistency;
    ++mc_frames;
    cov_lo = std::min(cov_lo, c.fraction_inside_95);
    cov_hi = std::max(cov_hi, c.fraction_inside_95);
    nees_lo = std::min(nees_lo, c.mean_nees);
    nees_hi = std::max(nees_hi, c.mean_nees);
    for (int a = 0; a < 6; ++a) {
      if (!std::isfinite(c.std_over_mean_sigma[a]) || !(c.mean_sigma[a] > 0.0)) continue;
      ratio_lo = std::min(ratio_lo, c.std_over_mean_sigma[a]);
      ratio_hi = std::max(ratio_hi, c.std_over_mean_sigma[a]);
    }
  }
  if (in.monte_carlo.empty()) {
    out << "Monte Carlo: not run\n";
  } else if (mc_frames == 0) {
    out << "Monte Carlo: " << in.monte_carlo.size() << " frame(s), no usable statistics\n";
  } else {
    out << "Monte Carlo: " << mc_frames << " frame(s), inside 95 % ellipsoid "
        << span(formatFixed(100.0 * cov_lo, 1), formatFixed(100.0 * cov_hi, 1)) << " %, mean NEES "
        << span(formatFixed(nees_lo, 2), formatFixed(nees_hi, 2));
    if (ratio_lo <= ratio_hi)
      out << ", std/sigma " << span(formatFixed(ratio_lo, 2), formatFixed(ratio_hi, 2));
    out << "\n";
  }
  const std::optional<std::vector<CorrelationRow>> rows = influenceCorrelations(in.frames);
  if (rows) {
    for (const CorrelationRow& row : *rows) {
      if (row.quantity == "RE" || row.quantity == "PE") {
        out << "strongest influences on " << row.quantity << ": " << topEntries(row, 3) << "\n";
      }
    }
  }
  out << "report: " << report_path << "\n";
  return out.str();
}

}  // namespace fidpose::tools
