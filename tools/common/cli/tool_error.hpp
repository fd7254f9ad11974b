// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <stdexcept>
#include <string>

namespace fidpose::tools {

/// A failure a host tool reports to its user as one line (caught in `main`, non-zero exit).
class ToolError : public std::runtime_error {
 public:
  explicit ToolError(const std::string& what) : std::runtime_error(what) {}
};

/// A mistake on the command line (unknown option, missing value, bad value): exit status 2.
class UsageError : public ToolError {
 public:
  explicit UsageError(const std::string& what) : ToolError(what) {}
};

}  // namespace fidpose::tools
