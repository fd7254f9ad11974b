// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/pose_log.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "geometry/rotation_conversions.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/json_value.hpp"

namespace fidpose::tools {
namespace {

LoggedPose readPose(const JsonValue& t) {
  LoggedPose p;
  const JsonValue& q = t["q_wxyz"];
  const JsonValue& tr = t["t"];
  const JsonValue& cov = t["cov"];
  if (!q.isArray() || q.size() != 4) throw ToolError("target.q_wxyz must hold 4 numbers");
  if (!tr.isArray() || tr.size() != 3) throw ToolError("target.t must hold 3 numbers");
  if (!cov.isArray() || cov.size() != 36) throw ToolError("target.cov must hold 36 numbers");
  const Eigen::Vector4d qv(q[0].asNumber(), q[1].asNumber(), q[2].asNumber(), q[3].asNumber());
  if (!qv.allFinite() || std::abs(qv.norm() - 1.0) > 1e-6)
    throw ToolError("target.q_wxyz is not a unit quaternion");
  const Eigen::Vector3d t_C(tr[0].asNumber(), tr[1].asNumber(), tr[2].asNumber());
  if (!t_C.allFinite()) throw ToolError("target.t is not finite");
  p.T_C_T = makePose(rotationFromQuaternionWxyz(qv.normalized()), t_C);
  for (int i = 0; i < 36; ++i) {
    const JsonValue& v = cov[static_cast<std::size_t>(i)];
    p.cov(i / 6, i % 6) = v.isNull() ? std::nan("") : v.asNumber();
  }
  p.inliers = t["inliers"].asInt();
  p.matched = t["matched"].asInt();
  p.rms_px = t["rms_px"].asNumber();
  // Optional (logs written before the noise model was recorded have neither).
  for (const auto& [name, value] : {std::pair<const char*, double*>{"tone_gamma", &p.tone_gamma},
                                    std::pair<const char*, double*>{"variance_factor", &p.variance_factor}}) {
    if (!t.has(name)) continue;
    const double v = t[name].asNumber();
    if (!std::isfinite(v) || v <= 0.0)
      throw ToolError(std::string("target.") + name + " is not a positive number");
    *value = v;
  }
  return p;
}

}  // namespace

std::vector<LoggedFrame> readDetectLog(const std::string& path) {
  std::istringstream in(readJsonInputText(path, "the pipeline's output"));
  std::vector<LoggedFrame> frames;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    try {
      const JsonValue v = JsonValue::parse(line);
      if (!v.isObject() || !v.has("image"))
        throw ToolError("not a line of 'fidpose detect --json' (no \"image\")");
      if (!v.has("target")) {
        throw ToolError(
            "the line has no \"target\": run 'fidpose detect' with --camera and --map of the target");
      }
      LoggedFrame f;
      f.image = v["image"].asString();
      f.line = line_no;
      if (v.has("width") || v.has("height")) {
        f.width = v["width"].asInt();
        f.height = v["height"].asInt();
        if (f.width <= 0 || f.height <= 0) throw ToolError("\"width\" and \"height\" must be positive");
      }
      for (const JsonValue& m : v["markers"].asArray()) {
        LoggedMarker lm;
        lm.id = m["id"].asInt();
        lm.dictionary = m["dictionary"].asString();
        lm.in_map = m.has("in_map") && m["in_map"].asBool();
        const JsonValue& c = m["corners"];
        if (!c.isArray() || c.size() != 4) throw ToolError("a marker's corners must be 4 points");
        for (std::size_t k = 0; k < 4; ++k) lm.corners[k] = Point2{c[k][0].asNumber(), c[k][1].asNumber()};
        f.markers.push_back(lm);
      }
      if (!v["target"].isNull()) {
        f.target = readPose(v["target"]);
      } else if (v.has("target_error")) {
        f.target_error = v["target_error"].asString();
      }
      frames.push_back(std::move(f));
    } catch (const ToolError& e) {
      throw ToolError(path + ": line " + std::to_string(line_no) + ": " + e.what());
    }
  }
  if (frames.empty()) throw ToolError(path + ": no frames in the pipeline's output");
  return frames;
}

}  // namespace fidpose::tools
