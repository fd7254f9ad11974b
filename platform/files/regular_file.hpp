// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <sys/stat.h>

#include <string>

namespace fidpose::platform {

/// Opens `path` for reading when it is a regular file (symbolic links followed): returns the descriptor
/// (O_RDONLY | O_CLOEXEC, blocking reads) or -1 with `error` set to one line naming the path and the real
/// cause: "cannot open 'x': No such file or directory", "... Permission denied", "... too many levels of
/// symbolic links (a loop?)", or "'x' is not a regular file (it is a FIFO)" (a folder, a device, a
/// socket). A FIFO is refused at once, never waited on for a writer. `info`, when not nullptr, gets the
/// file's fstat. Every reader of a file named by a user goes through this (readTextFile, key files, the
/// LCM log reader, the image reader). Init-time use.
int openRegularFile(const std::string& path, struct ::stat* info, std::string* error);

}  // namespace fidpose::platform
