// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>

#include <sys/stat.h>

namespace fidpose::platform {

/// Largest file readTextFile accepts by default, bytes.
inline constexpr std::size_t kMaxTextFileBytes = 16u << 20;

/// Opens the file `path` for reading and checks that it is a regular file, without waiting on the way (a
/// FIFO is refused at once, not waited on for a writer). The descriptor (O_CLOEXEC, O_NONBLOCK: a regular
/// file reads as usual), with `info` its fstat when not nullptr; -1 with `error` one line naming the path and
/// the reason ("cannot open 'k.hex': Permission denied", "'k.hex' is not a regular file (it is a FIFO)").
/// The one check of every file the tools and the node read (readTextFile, key files). Init-time use.
int openRegularFile(const std::string& path, struct ::stat* info, std::string* error);

/// Reads the whole regular file `path` into `text`. False, with `text` unchanged and `error` set to one line
/// naming the path and the reason ("cannot open 'x.yml': No such file or directory"), when it cannot be
/// opened or read, is not a regular file, or is larger than `max_bytes`. Init-time use (allocates).
bool readTextFile(const std::string& path, std::string* text, std::string* error,
                  std::size_t max_bytes = kMaxTextFileBytes);

}  // namespace fidpose::platform
