// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/bench_report.hpp"

#include <cmath>
#include <cstdio>

#include "tools/common/io/json_writer.hpp"

namespace fidpose::tools {

namespace {

constexpr int kTargetWidth = 1280;
constexpr int kTargetHeight = 960;
constexpr int kTargetMarkers = 12;

const BenchRow* findRow(const std::vector<BenchRow>& rows, const std::string& detector) {
  for (const BenchRow& r : rows) {
    if (r.width == kTargetWidth && r.height == kTargetHeight && r.markers_asked == kTargetMarkers &&
        r.detector == detector) {
      return &r;
    }
  }
  return nullptr;
}

}  // namespace

std::string BenchRow::caseLabel() const {
  return std::to_string(width) + "x" + std::to_string(height) + "/" + std::to_string(markers_asked);
}

std::string benchTable(const std::vector<BenchRow>& rows) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-14s %-17s %6s %9s %7s %5s %8s %8s %9s\n", "case", "detector", "frames",
                "median ms", "recall", "FP", "RMS px", "max px", "fidpose x");
  out += buf;
  std::string last_case;
  for (const BenchRow& r : rows) {
    const std::string label = r.caseLabel();
    if (!last_case.empty() && label != last_case) out += '\n';
    last_case = label;
    std::snprintf(buf, sizeof buf, "%-14s %-17s %6d %9.2f %7.3f %5d %8.3f %8.3f %9.2f\n", label.c_str(),
                  r.detector.c_str(), r.frames, r.median_ms, r.recall, r.false_positives, r.corner_rms_px,
                  r.max_corner_err_px, r.fidpose_speedup);
    out += buf;
  }
  return out;
}

std::vector<BenchTarget> benchTargets(const std::vector<BenchRow>& rows) {
  std::vector<BenchTarget> targets;
  const BenchRow* ours = findRow(rows, "fidpose");
  if (ours == nullptr) return targets;
  targets.push_back({"fidpose recall >= 0.99", ours->recall, 0.99, ours->recall >= 0.99});
  targets.push_back({"fidpose corner RMS <= 0.08 px", ours->corner_rms_px, 0.08,
                     std::isfinite(ours->corner_rms_px) && ours->corner_rms_px <= 0.08});
  if (const BenchRow* cv = findRow(rows, "opencv-default")) {
    const double limit = cv->median_ms / 3.0;
    targets.push_back(
        {"fidpose median ms <= 1/3 of opencv-default", ours->median_ms, limit, ours->median_ms <= limit});
  }
  if (const BenchRow* at = findRow(rows, "apriltag3-dec2")) {
    const double limit = at->median_ms / 8.0;
    targets.push_back(
        {"fidpose median ms <= 1/8 of apriltag3-dec2", ours->median_ms, limit, ours->median_ms <= limit});
  }
  return targets;
}

std::string targetsText(const std::vector<BenchTarget>& targets) {
  std::string out;
  char buf[256];
  for (const BenchTarget& t : targets) {
    std::snprintf(buf, sizeof buf, "target 1280x960/12: %-45s measured %8.3f, limit %8.3f: %s\n",
                  t.what.c_str(), t.measured, t.limit, t.holds ? "holds" : "FAILS");
    out += buf;
  }
  return out;
}

std::string benchJson(const std::vector<BenchRow>& rows, const std::vector<BenchTarget>& targets) {
  std::string out;
  for (const BenchRow& r : rows) {
    JsonWriter w;
    w.beginObject().key("row").beginObject();
    w.key("case").string(r.caseLabel()).key("width").number(r.width).key("height").number(r.height);
    w.key("markers")
        .number(r.markers_asked)
        .key("frames")
        .number(r.frames)
        .key("detector")
        .string(r.detector);
    w.key("median_ms").number(r.median_ms, 4).key("recall").number(r.recall, 4);
    w.key("truth_markers").number(r.truth_markers).key("false_positives").number(r.false_positives);
    w.key("corner_rms_px").number(r.corner_rms_px, 5).key("max_corner_err_px").number(r.max_corner_err_px, 5);
    w.key("mean_dx_px").number(r.mean_dx_px, 5).key("mean_dy_px").number(r.mean_dy_px, 5);
    w.key("fidpose_speedup").number(r.fidpose_speedup, 3);
    w.endObject().endObject();
    out += w.str() + '\n';
  }
  JsonWriter w;
  w.beginObject().key("targets").beginArray();
  for (const BenchTarget& t : targets) {
    w.beginObject().key("case").string("1280x960/12").key("what").string(t.what);
    w.key("measured").number(t.measured, 5).key("limit").number(t.limit, 5).key("holds").boolean(t.holds);
    w.endObject();
  }
  w.endArray().endObject();
  out += w.str() + '\n';
  return out;
}

}  // namespace fidpose::tools
