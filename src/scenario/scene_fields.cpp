// SPDX-License-Identifier: Apache-2.0
#include "scenario/scene_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/rotation_conversions.hpp"

namespace fidpose {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

bool readVector3(Fields& f, std::string_view key, Eigen::Vector3d* v, double limit) {
  double xyz[3];
  int n = 0;
  if (!f.numbers(key, xyz, 3, 3, &n)) return false;
  if (n != 3) return true;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(xyz[i]) > limit) {
      char why[96];
      std::snprintf(why, sizeof why, "must hold numbers in [-%g, %g], not %g", limit, limit, xyz[i]);
      return f.failAt(f.value(key)->items[static_cast<std::size_t>(i)], indexPath(f.pathOf(key), i), why);
    }
  }
  *v = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  return true;
}

bool readPoseKeys(Fields& f, Pose* T) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (!readVector3(f, "t_m", &t)) return false;
  if (f.has("rpy_deg") && f.has("q_wxyz")) return f.fail("q_wxyz", "give rpy_deg or q_wxyz, not both");
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  double w[4];
  int n = 0;
  if (!readVector3(f, "rpy_deg", &rpy_deg) || !f.numbers("q_wxyz", w, 4, 4, &n)) return false;
  if (f.has("rpy_deg")) {
    EulerZyx e;
    e.roll_x = rpy_deg.x() * kDegToRad;
    e.pitch_y = rpy_deg.y() * kDegToRad;
    e.yaw_z = rpy_deg.z() * kDegToRad;
    R = rotationFromEulerZyx(e);
  } else if (n == 4) {
    const Eigen::Vector4d q(w[0], w[1], w[2], w[3]);
    if (std::abs(q.norm() - 1.0) > 1e-6) {
      char norm[32];
      std::snprintf(norm, sizeof norm, "%.10g", q.norm());
      return f.fail("q_wxyz", std::string("must be a unit quaternion (norm ") + norm + ")");
    }
    R = rotationFromQuaternionWxyz(q.normalized());
  }
  *T = makePose(R, t);
  return true;
}

bool readPose(Fields f, Pose* T) {
  if (!f.allowKeys({"t_m", "rpy_deg", "q_wxyz"})) return false;
  return readPoseKeys(f, T);
}

Fields requiredSection(Fields& f, std::string_view key, ParseError* error) {
  f.require(key);
  const YamlNode* node = f.ok() ? f.value(key) : nullptr;
  if (node != nullptr && node->isNull()) f.fail(key, "must be a mapping of keys, not nothing");
  return Fields(f.ok() ? node : nullptr, f.pathOf(key), error);
}

Fields itemSection(const YamlNode& list, std::string_view list_path, std::size_t index, ParseError* error) {
  const YamlNode& item = list.items[index];
  const std::string path = indexPath(list_path, index);
  Fields f(&item, path, error);
  if (item.isNull()) f.failAt(item, path, "must be a mapping of keys, not nothing");
  return f;
}

const YamlNode* readSequence(Fields& f, std::string_view key, bool non_empty, std::string_view message) {
  const YamlNode* node = f.ok() ? f.value(key) : nullptr;
  if (node == nullptr) return nullptr;
  if (!node->isSequence() || (non_empty && node->items.empty())) {
    f.fail(key, message);
    return nullptr;
  }
  return node;
}

bool allowKeysFor(Fields& f, const std::vector<std::string_view>& allowed, std::string_view what) {
  if (!f.ok()) return false;
  if (!f.present()) return true;
  for (const YamlEntry& entry : f.node()->entries) {
    if (std::find(allowed.begin(), allowed.end(), entry.key) == allowed.end()) {
      return f.fail(entry.key, "unknown key for " + std::string(what));
    }
  }
  return true;
}

}  // namespace fidpose
