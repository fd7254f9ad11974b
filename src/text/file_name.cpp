// SPDX-License-Identifier: Apache-2.0
#include "text/file_name.hpp"

#include "text/utf8.hpp"

namespace fidpose {

const char* fileNameProblem(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxFileNameBytes) return "is longer than 128 bytes";
  if (name.front() == '.') return "starts with a dot";
  if (name.find('/') != std::string_view::npos) return "holds a '/'";
  if (name.find('\\') != std::string_view::npos) return "holds a '\\'";
  if (!validUtf8(name)) return "is not valid UTF-8";
  if (!printableUtf8(name)) return "holds a control character";
  return nullptr;
}

}  // namespace fidpose
