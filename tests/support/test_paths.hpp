// SPDX-License-Identifier: Apache-2.0
#pragma once

// Where the tests find the repository's files. One translation unit (test_paths.cpp) carries the absolute
// paths, so that every other test source compiles to the same bytes in any clone and hits the compiler
// cache (tools/test.sh configures ccache) wherever the clone lives.

#include <filesystem>

namespace fidpose::test {

/// The repository (CMake's PROJECT_SOURCE_DIR).
std::filesystem::path sourceDir();

/// The test data (tests/data, FIDPOSE_TESTDATA_DIR; tests/data/README.md).
std::filesystem::path testDataDir();

}  // namespace fidpose::test
