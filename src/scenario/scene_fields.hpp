// SPDX-License-Identifier: Apache-2.0
#pragma once

// The values of scene files that are more than one field, read over text/fields.hpp: 3-vectors, poses,
// the items of a list and the keys a kind of target or trajectory allows; and the targets' part of the
// reader. Internal to the scenario module (scene_file*.cpp).

#include <string>
#include <string_view>
#include <vector>

#include "geometry/pose.hpp"
#include "scenario/scene_file.hpp"
#include "scenario/scene_spec.hpp"
#include "text/fields.hpp"

namespace fidpose {

/// A 3-vector `key: [x, y, z]`, each |component| at most `limit` (a position's bound by default, metres;
/// refused at the component, "t_m[2]"); absent: `*v` keeps its value.
bool readVector3(Fields& f, std::string_view key, Eigen::Vector3d* v, double limit = kMaxScenePositionM);

/// The pose keys of `f`: `t_m: [x, y, z]` and `rpy_deg: [roll, pitch, yaw]` (R = Rz(yaw) Ry(pitch)
/// Rx(roll)) or `q_wxyz: [w, x, y, z]` (unit norm) instead of rpy_deg; each part optional (the origin,
/// the identity). Other keys of `f` are the caller's (a marker lists its pose among its own keys).
bool readPoseKeys(Fields& f, Pose* T);

/// A pose section: the pose keys and nothing else. Absent: the identity.
bool readPose(Fields f, Pose* T);

/// The required mapping `key` of `f`; a null value (`key:` with nothing) is refused, not defaulted.
Fields requiredSection(Fields& f, std::string_view key, ParseError* error);

/// Item `index` of the sequence `list` (named `list_path`) as a section; a null item is refused.
Fields itemSection(const YamlNode& list, std::string_view list_path, std::size_t index, ParseError* error);

/// The sequence `key` of `f` (null when absent or refused): not a sequence, or empty when `non_empty`,
/// is refused with `message`.
const YamlNode* readSequence(Fields& f, std::string_view key, bool non_empty, std::string_view message);

/// Fails on the first key of `f` not among `allowed`: "<path>: unknown key for <what>", at its value.
bool allowKeysFor(Fields& f, const std::vector<std::string_view>& allowed, std::string_view what);

/// Reads the required `targets` of the document `root` into spec->targets with their trajectories, and
/// spec->frames (scene_file_targets.cpp). The camera must have been read (its frame rate times the
/// trajectories).
bool readTargets(Fields& root, ParseError* error, SceneSpec* spec);

}  // namespace fidpose
