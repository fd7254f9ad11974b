// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/truth_file.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "geometry/rotation_conversions.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/json_value.hpp"
#include "tools/common/io/json_writer.hpp"

namespace fidpose::tools {
namespace {

constexpr int kPoseDecimals = 12;   // 1e-12 m and 1e-12 of a unit quaternion: far below any error studied
constexpr int kCornerDecimals = 6;  // micro-pixels

void vector3(JsonWriter& w, const char* key, const Eigen::Vector3d& v) {
  w.key(key).beginArray();
  for (int i = 0; i < 3; ++i) w.number(v[i], kPoseDecimals);
  w.endArray();
}

Eigen::Vector3d readVector3(const JsonValue& v, const char* what) {
  if (!v.isArray() || v.size() != 3) throw ToolError(std::string(what) + " must be a list of 3 numbers");
  return {v[0].asNumber(), v[1].asNumber(), v[2].asNumber()};
}

TruthTarget readTarget(const JsonValue& t) {
  TruthTarget out;
  out.name = t["name"].asString();
  const JsonValue& q = t["q_wxyz"];
  if (!q.isArray() || q.size() != 4) throw ToolError("q_wxyz must be a list of 4 numbers");
  const Eigen::Vector4d qv(q[0].asNumber(), q[1].asNumber(), q[2].asNumber(), q[3].asNumber());
  if (std::abs(qv.norm() - 1.0) > 1e-6) throw ToolError("q_wxyz is not a unit quaternion");
  out.T_C_T = makePose(rotationFromQuaternionWxyz(qv.normalized()), readVector3(t["t"], "t"));
  out.v_C = readVector3(t["v"], "v");
  out.w_C = readVector3(t["w"], "w");
  out.rotation_centre_C = readVector3(t["centre"], "centre");
  out.pose_index = t["pose_index"].asInt();
  out.run = t["run"].asInt();
  for (const JsonValue& m : t["markers"].asArray()) {
    TruthMarker tm;
    tm.id = m["id"].asInt();
    tm.dictionary = m["dictionary"].asString();
    tm.visible = m["visible"].asBool();
    tm.side_px = m["side_px"].asNumber();
    const JsonValue& c = m["corners"];
    if (!c.isArray() || c.size() != 4) throw ToolError("corners must be 4 points");
    for (std::size_t k = 0; k < 4; ++k) {
      if (!c[k].isArray() || c[k].size() != 2) throw ToolError("a corner must be [u, v]");
      tm.corners[k] = Point2{c[k][0].asNumber(), c[k][1].asNumber()};
    }
    out.markers.push_back(tm);
  }
  return out;
}

}  // namespace

std::string truthHeaderLine(const TruthHeader& h) {
  JsonWriter w;
  w.beginObject()
      .key("fidpose_truth")
      .number(1)
      .key("scene")
      .string(h.scene)
      .key("scene_name")
      .string(h.scene_name);
  w.key("seed").number(static_cast<long long>(h.seed)).key("frames").number(h.frames);
  w.key("width").number(h.width).key("height").number(h.height).key("camera").string(h.camera);
  w.key("targets").beginArray();
  for (const TruthTargetFiles& t : h.targets)
    w.beginObject().key("name").string(t.name).key("map").string(t.map).endObject();
  w.endArray().endObject();
  return w.str();
}

std::string truthFrameLine(const TruthFrame& f) {
  JsonWriter w;
  w.beginObject().key("frame").number(f.frame).key("image").string(f.image);
  w.key("utime").number(static_cast<long long>(f.utime)).key("targets").beginArray();
  for (const TruthTarget& t : f.targets) {
    w.beginObject().key("name").string(t.name);
    const Eigen::Vector4d q = quaternionWxyzFromRotation(t.T_C_T.linear());
    w.key("q_wxyz").beginArray();
    for (int i = 0; i < 4; ++i) w.number(q[i], kPoseDecimals);
    w.endArray();
    vector3(w, "t", t.T_C_T.translation());
    vector3(w, "v", t.v_C);
    vector3(w, "w", t.w_C);
    vector3(w, "centre", t.rotation_centre_C);
    w.key("pose_index").number(t.pose_index).key("run").number(t.run).key("markers").beginArray();
    for (const TruthMarker& m : t.markers) {
      w.beginObject().key("id").number(m.id).key("dictionary").string(m.dictionary);
      w.key("visible").boolean(m.visible).key("side_px").number(m.side_px, 3).key("corners").beginArray();
      for (const Point2& c : m.corners)
        w.beginArray().number(c.x, kCornerDecimals).number(c.y, kCornerDecimals).endArray();
      w.endArray().endObject();
    }
    w.endArray().endObject();
  }
  w.endArray().endObject();
  return w.str();
}

TruthFile TruthFile::load(const std::string& path) {
  std::istringstream in(readJsonInputText(path, "the truth file"));
  TruthFile file;
  file.folder = std::filesystem::path(path).parent_path().string();
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    try {
      const JsonValue v = JsonValue::parse(line);
      if (line_no == 1) {
        if (!v.isObject() || !v.has("fidpose_truth"))
          throw ToolError("not a fidpose truth file (its first line has no \"fidpose_truth\")");
        if (v["fidpose_truth"].asInt() != 1) throw ToolError("unsupported truth format version");
        TruthHeader& h = file.header;
        h.scene = v["scene"].asString();
        h.scene_name = v["scene_name"].asString();
        h.seed = static_cast<std::uint64_t>(v["seed"].asNumber());
        h.frames = v["frames"].asInt();
        h.width = v["width"].asInt();
        h.height = v["height"].asInt();
        h.camera = v["camera"].asString();
        for (const JsonValue& t : v["targets"].asArray())
          h.targets.push_back({t["name"].asString(), t["map"].asString()});
        continue;
      }
      TruthFrame f;
      f.frame = v["frame"].asInt();
      f.image = v["image"].asString();
      f.utime = static_cast<std::int64_t>(v["utime"].asNumber());
      for (const JsonValue& t : v["targets"].asArray()) f.targets.push_back(readTarget(t));
      if (f.targets.size() != file.header.targets.size())
        throw ToolError("the frame lists " + std::to_string(f.targets.size()) + " targets, the header " +
                        std::to_string(file.header.targets.size()));
      file.frames.push_back(std::move(f));
    } catch (const ToolError& e) {
      throw ToolError(path + ": line " + std::to_string(line_no) + ": " + e.what());
    }
  }
  if (line_no == 0) throw ToolError(path + ": the truth file is empty");
  if (static_cast<int>(file.frames.size()) != file.header.frames) {
    throw ToolError(path + ": the header announces " + std::to_string(file.header.frames) +
                    " frames, the file holds " + std::to_string(file.frames.size()) + " (truncated?)");
  }
  return file;
}

const TruthFrame* TruthFile::findImage(const std::string& name) const {
  for (const TruthFrame& f : frames) {
    if (f.image == name) return &f;
  }
  return nullptr;
}

int TruthFile::targetIndex(const std::string& name) const {
  for (std::size_t i = 0; i < header.targets.size(); ++i) {
    if (header.targets[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace fidpose::tools
