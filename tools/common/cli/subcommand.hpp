// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

namespace fidpose::tools {

/// One `fidpose <name>` subcommand: its help texts and its entry point.
struct Subcommand {
  const char* name;     ///< e.g. "detect"
  const char* summary;  ///< one line for `fidpose --help`
  const char* usage;    ///< the full text of `fidpose <name> --help`
  /// Runs with the arguments after the subcommand's name; returns the exit status. May throw ToolError
  /// (exit 1) or UsageError (exit 2), which `main` prints as one line.
  int (*run)(const std::vector<std::string>& args);
};

}  // namespace fidpose::tools
