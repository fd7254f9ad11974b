// SPDX-License-Identifier: Apache-2.0
#include "support/test_paths.hpp"

namespace fidpose::test {

std::filesystem::path sourceDir() { return FIDPOSE_SOURCE_DIR; }

std::filesystem::path testDataDir() { return FIDPOSE_TESTDATA_DIR; }

}  // namespace fidpose::test
