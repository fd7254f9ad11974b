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

/// Runs `program` with `args` and no standard input, capturing both streams; with `time_limit_s` > 0
/// under `timeout -s KILL`, so that a run that hangs ends with exit code 137 (128 + SIGKILL).
CliResult runProgram(const std::string& program, const std::vector<std::string>& args, int time_limit_s = 0);

/// The whole content of the file `path` ("" when it cannot be read).
std::string readFile(const std::filesystem::path& path);

/// Writes `bytes` to `path` (replacing it); throws std::runtime_error naming the path when it cannot.
void writeFile(const std::filesystem::path& path, const std::string& bytes);

/// A fresh, empty folder for one test under the build tree's scratch folder (one subfolder per process).
std::filesystem::path scratchDir(const std::string& name);

/// The non-empty lines of `text`.
std::vector<std::string> lines(const std::string& text);

/// Each line of `text` parsed as JSON.
std::vector<tools::JsonValue> jsonLines(const std::string& text);

/// The shared photographs' folder.
std::filesystem::path realDir();

}  // namespace fidpose::test
