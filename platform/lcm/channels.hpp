// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/status.hpp"

namespace fidpose::platform {

/// The channel names of DESIGN.md's LCM interface, without a prefix.
inline constexpr std::string_view kPoseChannel = "FIDPOSE_POSE";
inline constexpr std::string_view kDetectionsChannel = "FIDPOSE_DETECTIONS";
inline constexpr std::string_view kHealthChannel = "FIDPOSE_HEALTH";
inline constexpr std::string_view kImageChannel = "FIDPOSE_IMAGE";
inline constexpr std::string_view kMapUploadChannel = "FIDPOSE_MAP_UPLOAD";
inline constexpr std::string_view kMapAckChannel = "FIDPOSE_MAP_ACK";

/// Longest channel prefix, characters.
inline constexpr std::size_t kMaxChannelPrefixLength = 32;

/// The channels of one node. Several nodes share a network by giving each its own prefix.
struct ChannelNames {
  std::string pose;        ///< pose_t
  std::string detections;  ///< detections_t
  std::string health;      ///< health_t
  std::string image;       ///< image_t
  std::string map_upload;  ///< map_upload_t
  std::string map_ack;     ///< map_ack_t
};

/// Checks a channel prefix: empty (DESIGN.md's names as they are), or 1..kMaxChannelPrefixLength
/// characters of [A-Za-z0-9_] that start with a letter and do not end with '_' (the separator is added).
/// The charset keeps names free of the characters LCM's subscription patterns treat as regex syntax.
/// kInvalidArgument with a static reason when it breaks a rule.
Status validateChannelPrefix(std::string_view prefix);

/// The channel names with `prefix` applied: "<prefix>_FIDPOSE_POSE", ... ("FIDPOSE_POSE", ... when the
/// prefix is empty). Fails as validateChannelPrefix, leaving `names` unchanged. Init-time use (allocates).
Status makeChannelNames(std::string_view prefix, ChannelNames* names);

}  // namespace fidpose::platform
