// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string_view>

namespace fidpose {

/// Longest name, in bytes, that fileNameProblem accepts (with room for a suffix such as ".map.yaml"
/// under the usual 255-byte limit of a file name).
inline constexpr std::size_t kMaxFileNameBytes = 128;

/// Why `name` cannot become one file name inside an output folder, or nullptr when it can. A target's,
/// camera's or map's name that a tool turns into a file name must be one plain component: not empty, at
/// most kMaxFileNameBytes bytes, no '/' or '\', no leading dot (so neither "." nor ".." nor a hidden
/// file), and printable UTF-8 (printableUtf8: no control bytes). The reason is static text, e.g.
/// "holds a '/'". Allocation-free.
const char* fileNameProblem(std::string_view name);

}  // namespace fidpose
