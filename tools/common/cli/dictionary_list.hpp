// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "detect/detection.hpp"
#include "dict/dictionary.hpp"

namespace fidpose::tools {

/// The name reported for a detection: its dictionary's OpenCV name, or "DOTS" for a dot marker.
const char* markerTypeName(const MarkerDetection& marker);

/// Every dictionary name the tools accept, comma-separated, in OpenCV's enum order.
std::string validDictionaryNames();

/// Parses a comma-separated list of OpenCV dictionary names (e.g. "DICT_6X6_250,DICT_APRILTAG_36h11").
/// Throws UsageError naming an unknown entry and listing the valid names, or when the list is empty,
/// repeats a name, or has more than kMaxDictionariesPerPass entries.
std::vector<DictionaryId> parseDictionaryList(std::string_view list);

}  // namespace fidpose::tools
