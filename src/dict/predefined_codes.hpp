// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "dict/dictionary.hpp"

/// Internal to the dict module: the generated tables (predefined_codes.cpp, from tools/gen/).
namespace fidpose::detail {

/// The 22 predefined dictionaries, indexed by their DictionaryId value.
extern const Dictionary kPredefinedDictionaries[kDictionaryCount];
/// minimumHammingDistance() of each predefined dictionary, computed by the generator.
extern const int kPredefinedMinimumDistance[kDictionaryCount];

}  // namespace fidpose::detail
