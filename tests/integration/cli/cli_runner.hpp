// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tools/common/io/json_value.hpp"

namespace fidpose::test {

/// What a run of the fidpose binary printed and returned.
struct CliResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs the built fidpose binary with `args` (each passed as one argument), capturing both streams.
CliResult runFidpose(const std::vector<std::string>& args);

/// A fresh, empty folder for one test under the build tree's scratch folder (one subfolder per process).
std::filesystem::path scratchDir(const std::string& name);

/// The non-empty lines of `text`.
std::vector<std::string> lines(const std::string& text);

/// Each line of `text` parsed as JSON.
std::vector<tools::JsonValue> jsonLines(const std::string& text);

/// The shared photographs' folder.
std::filesystem::path realDir();

}  // namespace fidpose::test
