// SPDX-License-Identifier: Apache-2.0
// The tools' JSON reader (tools/common/io/json_value.hpp) on arbitrary text: never crashes; it returns a
// value or throws ToolError, nothing else.
#include "fuzz_input.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/json_value.hpp"

namespace {

// Walks the whole value through its public accessors.
std::size_t visit(const fidpose::tools::JsonValue& v, int depth) {
  using fidpose::tools::JsonValue;
  std::size_t n = 1;
  if (depth > 4000) return n;
  if (v.isArray()) {
    for (const JsonValue& e : v.asArray()) n += visit(e, depth + 1);
  } else if (v.isObject()) {
    for (const auto& [name, member] : v.asObject()) {
      FUZZ_CHECK(v.has(name));
      n += visit(member, depth + 1);
    }
  } else if (v.isString()) {
    n += v.asString().size();
  }
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose::tools;
  try {
    const JsonValue value = JsonValue::parse(fidpose::fuzz::asText(data, size));
    FUZZ_CHECK(visit(value, 0) >= 1);
  } catch (const ToolError&) {}
  return 0;
}
