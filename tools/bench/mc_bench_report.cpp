// SPDX-License-Identifier: Apache-2.0
// The text and JSON of `fidpose bench --monte-carlo`.
#include <cmath>
#include <cstdio>

#include "tools/bench/mc_bench.hpp"
#include "tools/common/io/json_writer.hpp"

namespace fidpose::tools {

namespace {

/// "%.*f" of a value, or "-" when it is not finite.
std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

}  // namespace

std::string mcBenchText(const McBenchResult& r) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Monte Carlo: scene %s, frame %d (%dx%d), target %s (%d markers in its map, %d drawn), "
                "%d noise realisations; the same images for every method, single-threaded\n",
                r.scene_name.c_str(), r.frame, r.width, r.height, r.target_name.c_str(), r.map_markers,
                r.visible_markers, r.realisations);
  out += buf;
  std::snprintf(buf, sizeof buf,
                "render: clean frame %.1f ms (once); sensor noise %.2f ms per realisation (median); "
                "excluded from the times below\n\n",
                r.render_ms, r.noise_median_ms);
  out += buf;
  std::snprintf(buf, sizeof buf, "%-26s %5s %5s %8s %8s | %-23s | %-23s | %6s %6s %9s\n", "method", "runs",
                "poses", "ms", "det ms", "RMS position x y z, mm", "RMS rotation x y z, deg", "NEES", "cov95",
                "x fidpose");
  out += buf;
  out += std::string(130, '-') + '\n';
  for (const McBenchRow& row : r.rows) {
    const std::string nees = row.has_covariance ? fixed(row.mean_nees, 2) : "none";
    const std::string cov = row.has_covariance ? fixed(row.coverage95, 3) : "none";
    std::snprintf(buf, sizeof buf, "%-26s %5d %5d %8.3f %8.3f | %7s %7s %7s | %7s %7s %7s | %6s %6s %9.2f\n",
                  row.method.c_str(), row.realisations, row.poses, row.median_ms, row.median_detect_ms,
                  fixed(row.rms_position_mm.x(), 3).c_str(), fixed(row.rms_position_mm.y(), 3).c_str(),
                  fixed(row.rms_position_mm.z(), 3).c_str(), fixed(row.rms_rotation_deg.x(), 4).c_str(),
                  fixed(row.rms_rotation_deg.y(), 4).c_str(), fixed(row.rms_rotation_deg.z(), 4).c_str(),
                  nees.c_str(), cov.c_str(), row.time_ratio);
    out += buf;
  }
  out +=
      "\nms: median per realisation of detect + pose (det ms: the detection call alone). Errors against the\n"
      "renderer's truth T_C_T over the poses obtained, in the camera frame C: position t_true - t_est, "
      "rotation\n"
      "the rotation vector of R_true R_est^T (DESIGN.md's convention); RMS about zero (bias included).\n"
      "NEES: mean of e^T cov^-1 e (6 when honest); cov95: fraction of the truths inside their 95 % "
      "ellipsoid\n"
      "(0.95 when honest). x fidpose: the method's ms / fidpose's. OpenCV: cv::aruco::detectMarkers "
      "(refinement\n"
      "NONE or SUBPIX), then cv::solvePnP on the corners of every detected map marker against its map "
      "corners,\n"
      "with the pipeline's camera matrix and distortion.\n";
  if (!r.note.empty()) out += r.note + "\n";
  if (!r.rows.empty()) {
    const double single =
        (r.render_ms + r.realisations * (r.noise_median_ms + r.rows.front().median_ms)) * 1e-3;
    std::snprintf(
        buf, sizeof buf,
        "fidpose pipeline single-threaded, from the medians: render + %d x (noise + detect + pose) = "
        "%.3f s\n",
        r.realisations, single);
    out += buf;
  }
  std::snprintf(
      buf, sizeof buf,
      "\ntarget: %s: measured %.3f (monteCarloFrame as fidpose eval runs it, %d threads, %d/%d poses), "
      "limit %.3f: %s\n",
      r.target.what.c_str(), r.target.measured, r.pipeline_jobs, r.pipeline_poses, r.realisations,
      r.target.limit, r.target.holds ? "holds" : "FAILS");
  out += buf;
  return out;
}

std::string mcBenchJson(const McBenchResult& r) {
  std::string out;
  {
    JsonWriter w;
    w.beginObject().key("mc_frame").beginObject();
    w.key("scene").string(r.scene_name).key("target").string(r.target_name).key("frame").number(r.frame);
    w.key("width").number(r.width).key("height").number(r.height).key("dictionary").string(r.dictionary);
    w.key("map_markers").number(r.map_markers).key("drawn_markers").number(r.visible_markers);
    w.key("realisations").number(r.realisations);
    w.key("render_ms").number(r.render_ms, 3).key("noise_median_ms").number(r.noise_median_ms, 4);
    w.key("note").string(r.note);
    w.endObject().endObject();
    out += w.str() + '\n';
  }
  for (const McBenchRow& row : r.rows) {
    JsonWriter w;
    w.beginObject().key("mc_row").beginObject();
    w.key("method")
        .string(row.method)
        .key("realisations")
        .number(row.realisations)
        .key("poses")
        .number(row.poses);
    w.key("median_ms").number(row.median_ms, 4).key("median_detect_ms").number(row.median_detect_ms, 4);
    w.key("rms_position_mm").beginArray();
    for (int i = 0; i < 3; ++i) w.number(row.rms_position_mm(i), 5);
    w.endArray().key("rms_rotation_deg").beginArray();
    for (int i = 0; i < 3; ++i) w.number(row.rms_rotation_deg(i), 6);
    w.endArray().key("has_covariance").boolean(row.has_covariance);
    w.key("mean_nees").number(row.mean_nees, 4).key("coverage95").number(row.coverage95, 4);
    w.key("time_ratio").number(row.time_ratio, 3);
    w.endObject().endObject();
    out += w.str() + '\n';
  }
  JsonWriter w;
  w.beginObject().key("mc_targets").beginArray();
  w.beginObject().key("what").string(r.target.what).key("measured").number(r.target.measured, 4);
  w.key("limit").number(r.target.limit, 4).key("holds").boolean(r.target.holds);
  w.key("jobs").number(r.pipeline_jobs).key("poses").number(r.pipeline_poses);
  w.endObject().endArray().endObject();
  out += w.str() + '\n';
  return out;
}

}  // namespace fidpose::tools
