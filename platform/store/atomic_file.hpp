// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "platform/store/store_syscalls.hpp"

namespace fidpose::platform {

/// The step of an atomic file replacement.
enum class FileStep : std::uint8_t {
  kNone = 0,   ///< no failure
  kPath,       ///< the path is empty or names a directory
  kOpenTemp,   ///< creating the temporary file
  kWrite,      ///< writing the bytes into it
  kSyncTemp,   ///< fsync of the temporary file
  kCloseTemp,  ///< closing it
  kRename,     ///< renaming it over the destination
  kOpenDir,    ///< opening the destination's directory
  kSyncDir,    ///< fsync of the directory (the rename is done; see replaceFileAtomically)
};

/// The outcome of replaceFileAtomically: success, or the step that failed and the errno it gave.
struct FileWriteResult {
  FileStep failed_step = FileStep::kNone;
  int error_number = 0;  ///< errno of the failed call; 0 on success

  [[nodiscard]] bool ok() const { return failed_step == FileStep::kNone; }
  /// One line naming the step, the file and the errno by name and text, e.g.
  /// "fsync of 'map.store.tmp' failed: EIO (Input/output error)"; "ok" on success. Allocates.
  [[nodiscard]] std::string describe(const std::string& path) const;
};

/// A few words naming the step ("fsync of", "renaming over", ...), static storage.
const char* fileStepName(FileStep step);

/// The temporary file replaceFileAtomically writes before renaming it: `path` + ".tmp", in the same
/// directory so that the rename stays on one file system.
std::string temporaryPathFor(const std::string& path);

/// Replaces the file `path` with `bytes` so that after a crash or power loss at any moment the file holds
/// either its old contents or all of the new ones:
///   1. create `path`.tmp (mode `mode`, truncated if a crash left one), write every byte, fsync, close;
///   2. rename it over `path` (atomic within a directory);
///   3. fsync the directory so the rename itself is durable.
/// A failure in steps 1-2 removes the temporary file and leaves `path` as it was. A failure of step 3
/// (kOpenDir, kSyncDir) comes after the rename: `path` already holds the new bytes, but whether that
/// survives a power loss is unknown. One writer per path at a time (the temporary name is fixed).
/// Retries on EINTR and short writes. Off the frame path: it blocks on the disk.
FileWriteResult replaceFileAtomically(const std::string& path, std::span<const std::uint8_t> bytes,
                                      unsigned mode = 0600);
/// As above, every file system call made through `sys` (tests inject faults there).
FileWriteResult replaceFileAtomically(StoreSyscalls& sys, const std::string& path,
                                      std::span<const std::uint8_t> bytes, unsigned mode = 0600);

/// Removes the file `path` and fsyncs its directory (kRename names a failed unlink, kOpenDir/kSyncDir the
/// directory steps). Used to undo a rename whose directory fsync failed.
FileWriteResult removeFileDurably(StoreSyscalls& sys, const std::string& path);

/// The outcome of readFileBytes: 0, or the errno of the failed call (ENOENT: no such file; EFBIG: longer
/// than the limit).
struct FileReadResult {
  int error_number = 0;
  [[nodiscard]] bool ok() const { return error_number == 0; }
};

/// Reads the whole file `path` (at most `max_bytes`) into `bytes` through `sys`, retrying EINTR. On failure
/// `bytes` is left empty. Off the frame path (allocates, blocks on the disk).
FileReadResult readFileBytes(StoreSyscalls& sys, const std::string& path, std::size_t max_bytes,
                             std::string* bytes);

/// The folder part of `path` ("." for a bare name, "/" for a file in the root).
std::string directoryOf(const std::string& path);

}  // namespace fidpose::platform
