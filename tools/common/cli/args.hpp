// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fidpose::tools {

/// One option a subcommand accepts: `--name` (a flag) or `--name VALUE` / `--name=VALUE`.
struct OptionSpec {
  std::string name;  ///< without the leading dashes
  bool takes_value = false;
};

/// A parsed command line: options by name (flags hold an empty string) and the positional arguments in
/// order. `--` ends the options; `-h` is read as `--help`.
class ParsedArgs {
 public:
  /// Parses `args` (the arguments after the subcommand's name). Throws UsageError on an unknown option or a
  /// missing value, naming the option.
  ParsedArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs);

  [[nodiscard]] bool has(const std::string& name) const { return options_.count(name) != 0; }
  /// The value of an option that takes one, or nothing when it was not given (the last one given wins).
  [[nodiscard]] std::optional<std::string> value(const std::string& name) const;
  /// The value of `name` as a positive integer; throws UsageError when it is not one.
  [[nodiscard]] std::optional<int> positiveInt(const std::string& name) const;
  /// The value of `name` as a finite number in lo..hi; throws UsageError when it is not one.
  [[nodiscard]] std::optional<double> number(const std::string& name, double lo, double hi) const;
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> options_;
  std::vector<std::string> positional_;
};

}  // namespace fidpose::tools
