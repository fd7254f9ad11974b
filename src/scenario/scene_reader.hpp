// SPDX-License-Identifier: Apache-2.0
#pragma once

// Typed reading of a parsed scene file with errors that name the key path, line and column. Internal to
// the scenario module (scene_file*.cpp).

#include <initializer_list>
#include <string>

#include "geometry/pose.hpp"
#include "scenario/scene_file.hpp"
#include "scenario/yaml_tree.hpp"

namespace fidpose::scenario {

/// Reads values out of YamlNodes; the first failure is kept in error() and every later call returns false.
class SceneReader {
 public:
  /// Fails at `node` with `message` (keeps the first failure); returns false.
  bool fail(const YamlNode& node, const std::string& path, const std::string& message);
  [[nodiscard]] const SceneError& error() const { return error_; }
  [[nodiscard]] bool failed() const { return !error_.ok(); }

  /// `node` must be a mapping whose keys are all among `allowed`.
  bool mapping(const YamlNode& node, const std::string& path, std::initializer_list<const char*> allowed);
  /// The entry `key` of a mapping; a missing required one is an error. Null when absent.
  const YamlNode* entry(const YamlNode& map, const std::string& path, const char* key, bool required);

  /// A finite number within [lo, hi]; when `key` is absent (optional) *value keeps its default.
  bool number(const YamlNode& map, const std::string& path, const char* key, double* value, bool required,
              double lo, double hi);
  /// An integer within [lo, hi]; defaults as number().
  bool integer(const YamlNode& map, const std::string& path, const char* key, long long* value, bool required,
               long long lo, long long hi);
  bool integer(const YamlNode& map, const std::string& path, const char* key, int* value, bool required,
               int lo, int hi);
  /// true / false.
  bool boolean(const YamlNode& map, const std::string& path, const char* key, bool* value, bool required);
  /// A scalar string.
  bool text(const YamlNode& map, const std::string& path, const char* key, std::string* value, bool required);
  /// A sequence of exactly `n` finite numbers (or between n_min and n, when n_min > 0), stored in `out`;
  /// *count (when given) receives how many were read.
  bool numbers(const YamlNode& node, const std::string& path, double* out, int n, int n_min = 0,
               int* count = nullptr);
  /// A 3-vector entry.
  bool vector3(const YamlNode& map, const std::string& path, const char* key, Eigen::Vector3d* v,
               bool required);
  /// A pose mapping {t_m: [x, y, z], rpy_deg: [roll, pitch, yaw]} (R = Rz(yaw) Ry(pitch) Rx(roll)) or with
  /// q_wxyz instead of rpy_deg; both parts optional (identity / origin).
  bool pose(const YamlNode& node, const std::string& path, Pose* T);

 private:
  SceneError error_;
};

/// "a.b" / "a[3]" path building.
inline std::string joinPath(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}
inline std::string indexPath(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

/// Reads `targets` (a sequence) into spec->targets and their trajectories (scene_file_targets.cpp).
bool readTargets(SceneReader& r, const YamlNode& targets, SceneSpec* spec);

}  // namespace fidpose::scenario
