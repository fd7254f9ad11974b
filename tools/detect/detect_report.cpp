// SPDX-License-Identifier: Apache-2.0
#include "tools/detect/detect_report.hpp"

#include <cstdio>

#include "text/utf8.hpp"
#include "tools/common/cli/dictionary_list.hpp"
#include "tools/common/io/json_writer.hpp"
#include "tools/detect/pose_report.hpp"

namespace fidpose::tools {

std::string detectionJsonLine(const InputFrame& frame, const std::vector<MarkerDetection>& markers,
                              double time_ms, const FramePoses* poses, double pose_time_ms,
                              const FrameNotes* notes) {
  JsonWriter w;
  w.beginObject().key("image").string(frame.path);
  if (!validUtf8(frame.path)) w.key("image_percent").string(percentEncoded(frame.path));
  if (frame.frame) w.key("frame").number(*frame.frame);
  w.key("width").number(frame.image.cols).key("height").number(frame.image.rows);
  if (notes != nullptr && notes->significant_bits > 0) {
    w.key("significant_bits").number(notes->significant_bits);
    w.key("significant_bits_source").string(notes->bits_source);
  }
  w.key("time_ms").number(time_ms, kTimeDecimals);
  if (poses != nullptr) w.key("pose_time_ms").number(pose_time_ms, kTimeDecimals);
  w.key("markers").beginArray();
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const MarkerDetection& m = markers[i];
    w.beginObject().key("id").number(m.id).key("dictionary").string(markerTypeName(m));
    w.key("corners").beginArray();
    for (const Point2& p : m.corners) {
      w.beginArray().number(p.x, kCornerDecimals).number(p.y, kCornerDecimals).endArray();
    }
    w.endArray().key("corner_sigma_px").beginArray();
    for (const double s : m.corner_sigma_px) w.number(s, kSigmaDecimals);
    w.endArray().key("margin").number(m.margin, kMarginDecimals);
    if (poses != nullptr && i < poses->markers.size()) {
      if (poses->has_map) w.key("in_map").boolean(poses->markers[i].in_map);
      writeMarkerPose(w, poses->markers[i]);
    }
    w.endObject();
  }
  w.endArray();
  if (poses != nullptr) writeTargetPose(w, *poses);
  if (notes != nullptr && !notes->warnings.empty()) {
    w.key("warnings").beginArray();
    for (const std::string& warning : notes->warnings) w.string(warning);
    w.endArray();
  }
  w.endObject();
  return w.str();
}

std::string detectionSummary(const InputFrame& frame, const std::vector<MarkerDetection>& markers,
                             double time_ms, const FramePoses* poses) {
  std::string out = frame.path;
  char buf[256];
  if (frame.frame) {
    std::snprintf(buf, sizeof buf, " [frame %d]", *frame.frame);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, ": %dx%d, %zu marker%s, %.3f ms\n", frame.image.cols, frame.image.rows,
                markers.size(), markers.size() == 1 ? "" : "s", time_ms);
  out += buf;
  if (poses != nullptr) out += targetPoseLine(*poses);
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const MarkerDetection& m = markers[i];
    double sigma = 0.0;
    for (const double s : m.corner_sigma_px) sigma += s / 4.0;
    std::snprintf(buf, sizeof buf, "  %-20s id %4d  corners", markerTypeName(m), m.id);
    out += buf;
    for (const Point2& p : m.corners) {
      std::snprintf(buf, sizeof buf, " (%.2f, %.2f)", p.x, p.y);
      out += buf;
    }
    std::snprintf(buf, sizeof buf, "  sigma %.3f px  margin %.2f%s\n", sigma, m.margin,
                  poses != nullptr && poses->has_map && i < poses->markers.size() && !poses->markers[i].in_map
                      ? "  (not in the map)"
                      : "");
    out += buf;
    if (poses != nullptr && i < poses->markers.size()) out += markerPoseLine(poses->markers[i]);
  }
  return out;
}

}  // namespace fidpose::tools
