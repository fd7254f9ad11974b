// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/map_file.hpp"

#include "map/map_yaml.hpp"
#include "platform/files/text_file.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

void loadMarkerMapFile(const std::string& path, MarkerMap* map) {
  std::string text;
  std::string error;
  if (!platform::readTextFile(path, &text, &error)) throw ToolError("map: " + error);
  if (map->capacity() == 0 && !map->init(MarkerMap::kDefaultCapacity).ok()) {
    throw ToolError("map: cannot allocate the marker map");
  }
  const ParseError e = parseMarkerMap(text, map);
  if (!e.ok()) throw ToolError("map '" + path + "': " + e.message);
}

}  // namespace fidpose::tools
