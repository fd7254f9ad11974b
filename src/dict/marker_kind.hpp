// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace fidpose {

/// What kind of marker a detection or a map entry is: a coded marker of one of the dictionaries
/// (dict/dictionary.hpp) or a dot marker (dots/dot_layout.hpp).
enum class MarkerKind : std::uint8_t {
  kDictionary,  ///< an ArUco/AprilTag-style coded marker; `id` is its dictionary id
  kDots,  ///< a square frame with k internal dots; `id` is k (its vertex order is left to the pose stage)
};

}  // namespace fidpose
