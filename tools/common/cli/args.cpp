// SPDX-License-Identifier: Apache-2.0
#include "tools/common/cli/args.hpp"

#include <charconv>
#include <sstream>

#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

ParsedArgs::ParsedArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs) {
  bool options_ended = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (options_ended || arg.size() < 2 || arg[0] != '-') {
      positional_.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_ended = true;
      continue;
    }
    if (arg == "-h") {
      options_["help"] = "";
      continue;
    }
    if (arg.rfind("--", 0) != 0) throw UsageError("unknown option '" + arg + "'");
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name.resize(eq);
    }
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& s : specs) {
      if (s.name == name) spec = &s;
    }
    if (name == "help") {
      options_["help"] = "";
      continue;
    }
    if (spec == nullptr) throw UsageError("unknown option '--" + name + "'");
    if (!spec->takes_value) {
      if (inline_value) throw UsageError("option '--" + name + "' takes no value");
      options_[name] = "";
    } else if (inline_value) {
      options_[name] = *inline_value;
    } else {
      if (i + 1 >= args.size()) throw UsageError("option '--" + name + "' needs a value");
      options_[name] = args[++i];
    }
  }
}

std::optional<std::string> ParsedArgs::value(const std::string& name) const {
  const auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> ParsedArgs::positiveInt(const std::string& name) const {
  const std::optional<std::string> text = value(name);
  if (!text) return std::nullopt;
  int n = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, n);
  if (ec != std::errc() || ptr != end || n <= 0) {
    throw UsageError("option '--" + name + "' needs a positive integer, got '" + *text + "'");
  }
  return n;
}

std::optional<double> ParsedArgs::number(const std::string& name, double lo, double hi) const {
  const std::optional<std::string> text = value(name);
  if (!text) return std::nullopt;
  double v = 0.0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (text->empty() || ec != std::errc() || ptr != end || !(v >= lo && v <= hi)) {
    std::ostringstream range;
    range << lo << ".." << hi;
    throw UsageError("option '--" + name + "' needs a number in " + range.str() + ", got '" + *text + "'");
  }
  return v;
}

}  // namespace fidpose::tools
