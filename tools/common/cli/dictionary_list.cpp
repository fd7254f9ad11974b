// SPDX-License-Identifier: Apache-2.0
#include "tools/common/cli/dictionary_list.hpp"

#include <algorithm>

#include "detect/detector.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

const char* markerTypeName(const MarkerDetection& marker) {
  if (marker.kind == MarkerKind::kDots) return "DOTS";
  return dictionary(marker.dictionary).name;
}

std::string validDictionaryNames() {
  std::string names;
  for (int i = 0; i < kDictionaryCount; ++i) {
    if (i > 0) names += ", ";
    names += dictionary(static_cast<DictionaryId>(i)).name;
  }
  return names;
}

std::vector<DictionaryId> parseDictionaryList(std::string_view list) {
  std::vector<DictionaryId> ids;
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t end = list.find(',', start);
    if (end == std::string_view::npos) end = list.size();
    const std::string_view name = list.substr(start, end - start);
    if (name.empty()) throw UsageError("empty dictionary name in '" + std::string(list) + "'");
    const Dictionary* dict = findDictionary(name);
    if (dict == nullptr) {
      throw UsageError("unknown dictionary '" + std::string(name) +
                       "'; valid names: " + validDictionaryNames());
    }
    if (std::find(ids.begin(), ids.end(), dict->id) != ids.end()) {
      throw UsageError("dictionary '" + std::string(name) + "' given twice");
    }
    ids.push_back(dict->id);
    start = end + 1;
  }
  if (ids.size() > static_cast<std::size_t>(kMaxDictionariesPerPass)) {
    throw UsageError("at most " + std::to_string(kMaxDictionariesPerPass) + " dictionaries per pass, got " +
                     std::to_string(ids.size()));
  }
  return ids;
}

}  // namespace fidpose::tools
