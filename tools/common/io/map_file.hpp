// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "map/marker_map.hpp"

namespace fidpose::tools {

/// Reads the marker map file `path` (map/marker_map_format.md) into `map` (initialised here with
/// MarkerMap::kDefaultCapacity unless it already has storage). Throws ToolError with one line naming the
/// file and the parser's line, marker and field ("map 'board.yml': line 12: markers[2].side_m: must be a
/// positive finite number (got -0.05)") when it cannot be read or does not follow the format.
void loadMarkerMapFile(const std::string& path, MarkerMap* map);

}  // namespace fidpose::tools
