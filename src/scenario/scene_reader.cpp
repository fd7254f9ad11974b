// SPDX-License-Identifier: Apache-2.0
#include "scenario/scene_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/rotation_conversions.hpp"

namespace fidpose::scenario {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::string shown(const YamlNode& node) {
  if (node.kind == YamlNode::Kind::kScalar) {
    std::string s(1, '\'');
    s.append(node.text, 0, std::min<std::size_t>(node.text.size(), 40));
    s.push_back('\'');
    return s;
  }
  if (node.kind == YamlNode::Kind::kMapping) return "a mapping";
  if (node.kind == YamlNode::Kind::kSequence) return "a sequence";
  return "nothing";
}

std::string numberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::string SceneError::toString() const {
  std::string s;
  if (line > 0) s = "line " + std::to_string(line) + ", column " + std::to_string(column) + ": ";
  if (!path.empty()) s += path + ": ";
  return s + message;
}

bool SceneReader::fail(const YamlNode& node, const std::string& path, const std::string& message) {
  if (error_.ok()) {
    error_.line = node.line;
    error_.column = node.column;
    error_.path = path;
    error_.message = message;
  }
  return false;
}

bool SceneReader::mapping(const YamlNode& node, const std::string& path,
                          std::initializer_list<const char*> allowed) {
  if (failed()) return false;
  if (node.kind != YamlNode::Kind::kMapping) return fail(node, path, "must be a mapping, not " + shown(node));
  for (const YamlEntry& entry : node.entries) {
    const std::string& key = entry.key;
    const YamlNode& value = entry.value;
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      return fail(value, joinPath(path, key.c_str()), "unknown key (expected one of: " + list + ")");
    }
  }
  return true;
}

const YamlNode* SceneReader::entry(const YamlNode& map, const std::string& path, const char* key,
                                   bool required) {
  if (failed()) return nullptr;
  const YamlNode* n = map.find(key);
  if (n == nullptr && required) fail(map, joinPath(path, key), "is required");
  return n;
}

bool SceneReader::number(const YamlNode& map, const std::string& path, const char* key, double* value,
                         bool required, double lo, double hi) {
  const YamlNode* n = entry(map, path, key, required);
  if (n == nullptr) return !failed();
  double v = 0.0;
  if (n->kind != YamlNode::Kind::kScalar || n->quoted || !scalarToDouble(*n, &v)) {
    return fail(*n, joinPath(path, key), "must be a finite number, not " + shown(*n));
  }
  if (v < lo || v > hi) {
    return fail(
        *n, joinPath(path, key),
        "must be within [" + numberText(lo) + ", " + numberText(hi) + "] (got " + numberText(v) + ")");
  }
  *value = v;
  return true;
}

bool SceneReader::integer(const YamlNode& map, const std::string& path, const char* key, long long* value,
                          bool required, long long lo, long long hi) {
  const YamlNode* n = entry(map, path, key, required);
  if (n == nullptr) return !failed();
  std::int64_t v = 0;
  if (n->kind != YamlNode::Kind::kScalar || n->quoted || !scalarToInt(*n, &v)) {
    return fail(*n, joinPath(path, key), "must be an integer, not " + shown(*n));
  }
  if (v < lo || v > hi) {
    return fail(*n, joinPath(path, key),
                "must be within " + std::to_string(lo) + ".." + std::to_string(hi) + " (got " +
                    std::to_string(v) + ")");
  }
  *value = v;
  return true;
}

bool SceneReader::integer(const YamlNode& map, const std::string& path, const char* key, int* value,
                          bool required, int lo, int hi) {
  long long v = *value;
  if (!integer(map, path, key, &v, required, lo, hi)) return false;
  *value = static_cast<int>(v);
  return true;
}

bool SceneReader::boolean(const YamlNode& map, const std::string& path, const char* key, bool* value,
                          bool required) {
  const YamlNode* n = entry(map, path, key, required);
  if (n == nullptr) return !failed();
  if (n->kind != YamlNode::Kind::kScalar || n->quoted || !scalarToBool(*n, value)) {
    return fail(*n, joinPath(path, key), "must be true or false, not " + shown(*n));
  }
  return true;
}

bool SceneReader::text(const YamlNode& map, const std::string& path, const char* key, std::string* value,
                       bool required) {
  const YamlNode* n = entry(map, path, key, required);
  if (n == nullptr) return !failed();
  if (n->kind != YamlNode::Kind::kScalar || n->text.empty())
    return fail(*n, joinPath(path, key), "must be a non-empty text, not " + shown(*n));
  *value = n->text;
  return true;
}

bool SceneReader::numbers(const YamlNode& node, const std::string& path, double* out, int n, int n_min,
                          int* count) {
  if (failed()) return false;
  const int lo = n_min > 0 ? n_min : n;
  const std::string want = lo == n ? std::to_string(n) : std::to_string(lo) + " to " + std::to_string(n);
  if (node.kind != YamlNode::Kind::kSequence)
    return fail(node, path, "must be a list of " + want + " numbers");
  const int size = static_cast<int>(node.items.size());
  if (size < lo || size > n) {
    return fail(node, path, "must hold " + want + " numbers (got " + std::to_string(size) + ")");
  }
  for (int i = 0; i < size; ++i) {
    const YamlNode& item = node.items[static_cast<std::size_t>(i)];
    if (item.kind != YamlNode::Kind::kScalar || item.quoted || !scalarToDouble(item, &out[i])) {
      return fail(item, indexPath(path, static_cast<std::size_t>(i)),
                  "must be a finite number, not " + shown(item));
    }
  }
  if (count != nullptr) *count = size;
  return true;
}

bool SceneReader::vector3(const YamlNode& map, const std::string& path, const char* key, Eigen::Vector3d* v,
                          bool required) {
  const YamlNode* n = entry(map, path, key, required);
  if (n == nullptr) return !failed();
  double xyz[3];
  if (!numbers(*n, joinPath(path, key), xyz, 3)) return false;
  *v = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  return true;
}

bool SceneReader::pose(const YamlNode& node, const std::string& path, Pose* T) {
  if (!mapping(node, path, {"t_m", "rpy_deg", "q_wxyz"})) return false;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (!vector3(node, path, "t_m", &t, false)) return false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const YamlNode* rpy = node.find("rpy_deg");
  const YamlNode* q = node.find("q_wxyz");
  if (rpy != nullptr && q != nullptr)
    return fail(*q, joinPath(path, "q_wxyz"), "give rpy_deg or q_wxyz, not both");
  if (rpy != nullptr) {
    double a[3];
    if (!numbers(*rpy, joinPath(path, "rpy_deg"), a, 3)) return false;
    EulerZyx e;
    e.roll_x = a[0] * kDegToRad;
    e.pitch_y = a[1] * kDegToRad;
    e.yaw_z = a[2] * kDegToRad;
    R = rotationFromEulerZyx(e);
  } else if (q != nullptr) {
    double w[4];
    if (!numbers(*q, joinPath(path, "q_wxyz"), w, 4)) return false;
    const Eigen::Vector4d qv(w[0], w[1], w[2], w[3]);
    if (std::abs(qv.norm() - 1.0) > 1e-6) {
      return fail(*q, joinPath(path, "q_wxyz"),
                  "must be a unit quaternion (norm " + numberText(qv.norm()) + ")");
    }
    R = rotationFromQuaternionWxyz(qv.normalized());
  }
  *T = makePose(R, t);
  return true;
}

}  // namespace fidpose::scenario
