// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "core/status.hpp"
#include "dict/dictionary.hpp"
#include "map/marker_map.hpp"

namespace fidpose {

/// Where a generated board puts the origin of its target frame T. In both cases T's x axis points right
/// and y up along the board as printed, z out of the board (towards the viewer), and every marker lies
/// in the plane z = 0 with its own axes parallel to T's.
enum class BoardOrigin : std::uint8_t {
  kCentre,      ///< the centre of the board's marker area
  kBottomLeft,  ///< the outer bottom-left corner of the bottom-left marker: all corners have x, y >= 0
};

/// Fills `map` (cleared first) with a rows x cols grid of dictionary markers of side `side_m` spaced by
/// `gap_m` (metres, between neighbouring markers' black squares). Marker (r, c), r = 0 the top row and
/// c = 0 the left column, has id first_id + r * cols + c (row-major from the top-left, as OpenCV's grid
/// boards). With pitch p = side_m + gap_m and the kCentre origin its centre is at
///   x = (c - (cols - 1) / 2) * p,  y = ((rows - 1) / 2 - r) * p,  z = 0.
/// Name "grid <rows>x<cols> <dictionary>", version 0, frame described in words.
/// kInvalidArgument (map unchanged) for rows or cols < 1, a side not positive and finite, a gap negative
/// or not finite, or ids beyond the dictionary; kCapacityExceeded (map unchanged) when the map is too small.
Status makeGridBoard(int rows, int cols, double side_m, double gap_m, DictionaryId dictionary, int first_id,
                     MarkerMap* map, BoardOrigin origin = BoardOrigin::kCentre);

/// As makeGridBoard(), with dot markers: marker (r, c) has first_dots + r * cols + c dots, so a board holds
/// at most kMaxDots markers (dot counts are the ids and must be unique). kInvalidArgument (map unchanged)
/// when a dot count falls outside 1..kMaxDots or the other parameters are invalid.
Status makeDotGridBoard(int rows, int cols, double side_m, double gap_m, int first_dots, MarkerMap* map,
                        BoardOrigin origin = BoardOrigin::kCentre);

}  // namespace fidpose
