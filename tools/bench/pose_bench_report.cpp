// SPDX-License-Identifier: Apache-2.0
// Targets, table and JSON of the pose benchmark (declared in pose_bench.hpp).
#include <cmath>
#include <cstdio>

#include "tools/bench/pose_bench.hpp"
#include "tools/common/io/json_writer.hpp"

namespace fidpose::tools {

namespace {

constexpr double kP3PLimitNs = 500.0;
constexpr double kFullPoseLimitUs = 50.0;
constexpr double kNeesExpected = 6.0;
constexpr double kNeesTolerance = 0.10;
/// "No worse" compares medians of the same problems; two methods that converge to the same minimum differ
/// only by their stopping rules (fidpose stops when a step would lower the cost by less than 1e-12 of
/// it, about 1e-6 sigma), which this relative tolerance absorbs (it is not a statistical allowance).
constexpr double kSameSolution = 1e-6;

/// The rows of one case: fidpose's first, then the OpenCV methods.
std::vector<const PoseBenchRow*> caseRows(const PoseBenchResult& r, const std::string& label) {
  std::vector<const PoseBenchRow*> rows;
  for (const PoseBenchRow& row : r.rows) {
    if (row.case_label == label) rows.push_back(&row);
  }
  return rows;
}

std::vector<std::string> caseLabels(const PoseBenchResult& r) {
  std::vector<std::string> labels;
  for (const PoseBenchRow& row : r.rows) {
    if (labels.empty() || labels.back() != row.case_label) labels.push_back(row.case_label);
  }
  return labels;
}

}  // namespace

std::vector<BenchTarget> poseBenchTargets(const PoseBenchResult& result) {
  std::vector<BenchTarget> targets;
  targets.push_back({"P3P ns per solve <= 500", result.p3p_ns, kP3PLimitNs, result.p3p_ns <= kP3PLimitNs});
  for (const std::string& label : caseLabels(result)) {
    const std::vector<const PoseBenchRow*> rows = caseRows(result, label);
    const PoseBenchRow& ours = *rows.front();
    if (label.rfind("board", 0) == 0) {
      targets.push_back({label + ": full pose median us <= 50", ours.median_us, kFullPoseLimitUs,
                         ours.median_us <= kFullPoseLimitUs});
    }
    double best_t = INFINITY, best_r = INFINITY;
    std::string best_t_name, best_r_name;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (rows[i]->t_err_mm_median < best_t) {
        best_t = rows[i]->t_err_mm_median;
        best_t_name = rows[i]->method;
      }
      if (rows[i]->r_err_deg_median < best_r) {
        best_r = rows[i]->r_err_deg_median;
        best_r_name = rows[i]->method;
      }
    }
    targets.push_back({label + ": median t error mm <= best OpenCV (" + best_t_name + ")",
                       ours.t_err_mm_median, best_t, ours.t_err_mm_median <= best_t * (1 + kSameSolution)});
    targets.push_back({label + ": median rot error deg <= best OpenCV (" + best_r_name + ")",
                       ours.r_err_deg_median, best_r, ours.r_err_deg_median <= best_r * (1 + kSameSolution)});
    const double covered = static_cast<double>(ours.with_covariance) / ours.problems;
    targets.push_back({label + ": poses with a covariance (OpenCV: none)", covered, 1.0, covered >= 1.0});
    // A Gaussian puts 0.1 % outside the 99.9 % ellipsoid: allow three binomial standard deviations more.
    const double n = ours.confident;
    const double outlier_limit = 0.001 * n + 3.0 * std::sqrt(0.001 * 0.999 * n);
    targets.push_back({label + ": confident poses outside their 99.9 % ellipsoid",
                       static_cast<double>(ours.confident_outliers), outlier_limit,
                       ours.confident_outliers <= outlier_limit});
    targets.push_back({label + ": confidently flipped poses (wrong planar solution, not ambiguous)",
                       static_cast<double>(ours.confident_flips), 0.0, ours.confident_flips == 0});
    targets.push_back({label + ": mean NEES within 10 % of 6", ours.nees_mean,
                       kNeesExpected * (1 + kNeesTolerance),
                       std::abs(ours.nees_mean - kNeesExpected) <= kNeesTolerance * kNeesExpected});
  }
  return targets;
}

std::string poseBenchText(const PoseBenchResult& result) {
  std::string out;
  char buf[320];
  std::snprintf(
      buf, sizeof buf,
      "pose: %d problems per case, camera 1280x960 f 1000 px with k1 -0.05 k2 0.01, corner noise sigma "
      "0.1-0.3 px per marker, the same corners for every method\n",
      result.problems);
  out += buf;
  std::snprintf(buf, sizeof buf, "P3P (Lambda Twist): %.1f ns per solve\n\n", result.p3p_ns);
  out += buf;
  std::snprintf(buf, sizeof buf, "%-30s %-19s %9s %7s %17s %17s %7s %7s %5s %7s %6s %4s %5s %6s %5s\n",
                "case", "method", "median us", "time x", "t err mm med/p95", "rot deg med/p95", "t err x",
                "rot x", "fail", "NEES", "cov95", "cov", "ambig", ">99.9%", "flips");
  out += buf;
  for (const PoseBenchRow& r : result.rows) {
    char nees[16] = "-", cover[16] = "-", ambig[16] = "-", outliers[16] = "-", flips[16] = "-";
    if (r.has_covariance) {
      std::snprintf(nees, sizeof nees, "%.2f", r.nees_mean);
      std::snprintf(cover, sizeof cover, "%.1f%%", 100.0 * r.coverage95);
      std::snprintf(ambig, sizeof ambig, "%d", r.ambiguous);
      std::snprintf(outliers, sizeof outliers, "%d", r.confident_outliers);
      std::snprintf(flips, sizeof flips, "%d", r.confident_flips);
    }
    std::snprintf(
        buf, sizeof buf,
        "%-30s %-19s %9.2f %7.2f %8.4f/%-8.4f %8.4f/%-8.4f %7.2f %7.2f %5d %7s %6s %4s %5s %6s %5s\n",
        r.case_label.c_str(), r.method.c_str(), r.median_us, r.time_ratio, r.t_err_mm_median, r.t_err_mm_p95,
        r.r_err_deg_median, r.r_err_deg_p95, r.t_err_ratio, r.r_err_ratio, r.failures, nees, cover,
        r.has_covariance ? "yes" : "no", ambig, outliers, flips);
    out += buf;
  }
  out +=
      "\n\"time x\", \"t err x\", \"rot x\": the method's median time, translation error and rotation error "
      "/ "
      "fidpose's (above 1: fidpose faster or more accurate). fidpose: board = TargetPoseEstimator "
      "(P3P-RANSAC, "
      "LM on the corners' covariances, pose covariance), single marker = estimateMarkerPose (both planar "
      "solutions, best reported). OpenCV: cv::solvePnP without a guess, cv::solvePnPRansac with its "
      "defaults. "
      "Times are single calls on this machine now, inputs converted beforehand. NEES = e^T cov^-1 e (6 when "
      "the "
      "covariance is honest) and cov95 = truths inside the 95 % ellipsoid, both over the poses not flagged "
      "ambiguous (an ambiguous pose's covariance describes its own branch of the planar pair only); ambig = "
      "poses flagged ambiguous; >99.9% = poses not flagged ambiguous whose truth is outside their 99.9 % "
      "ellipsoid (0.1 % expected), flips = those of them in the wrong planar branch. \"No worse\" compares "
      "medians over the same problems, equal to 1e-6 relative (methods reaching the same minimum).\n\n";
  for (const BenchTarget& t : result.targets) {
    std::snprintf(buf, sizeof buf, "target pose: %-84s measured %10.4f, limit %10.4f: %s\n", t.what.c_str(),
                  t.measured, t.limit, t.holds ? "holds" : "FAILS");
    out += buf;
  }
  return out;
}

std::string poseBenchJson(const PoseBenchResult& result) {
  std::string out;
  {
    JsonWriter w;
    w.beginObject().key("p3p_ns_per_solve").number(result.p3p_ns, 2).endObject();
    out += w.str() + '\n';
  }
  for (const PoseBenchRow& r : result.rows) {
    JsonWriter w;
    w.beginObject().key("pose_row").beginObject();
    w.key("case").string(r.case_label).key("method").string(r.method).key("problems").number(r.problems);
    w.key("failures").number(r.failures).key("median_us").number(r.median_us, 3);
    w.key("t_err_mm_median").number(r.t_err_mm_median, 5).key("t_err_mm_p95").number(r.t_err_mm_p95, 5);
    w.key("r_err_deg_median").number(r.r_err_deg_median, 6).key("r_err_deg_p95").number(r.r_err_deg_p95, 6);
    w.key("has_covariance").boolean(r.has_covariance);
    if (r.has_covariance) {
      w.key("nees_mean").number(r.nees_mean, 4).key("coverage95").number(r.coverage95, 4);
      w.key("ambiguous").number(r.ambiguous).key("confident_outliers").number(r.confident_outliers);
      w.key("confident_flips").number(r.confident_flips);
    }
    w.key("time_ratio").number(r.time_ratio, 3).key("t_err_ratio").number(r.t_err_ratio, 3);
    w.key("r_err_ratio").number(r.r_err_ratio, 3);
    w.endObject().endObject();
    out += w.str() + '\n';
  }
  JsonWriter w;
  w.beginObject().key("pose_targets").beginArray();
  for (const BenchTarget& t : result.targets) {
    w.beginObject().key("what").string(t.what).key("measured").number(t.measured, 5);
    w.key("limit").number(t.limit, 5).key("holds").boolean(t.holds).endObject();
  }
  w.endArray().endObject();
  out += w.str() + '\n';
  return out;
}

}  // namespace fidpose::tools
