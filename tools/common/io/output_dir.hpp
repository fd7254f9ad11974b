// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace fidpose::tools {

/// The folder a command writes its results into (`--out`, `--draw`): every file goes inside it, each
/// written atomically (a temporary file in the same folder, renamed over the name: a crash or a failed
/// write leaves the old file or the whole new one, never a part).
///
/// A name given to write() is a relative path of plain components, each passing fileNameProblem
/// (text/file_name.hpp: no "..", no leading dot, no control bytes), so that no name taken from an input
/// (a target's name, an input image's relative path) can reach outside the folder. Subfolders are created
/// as needed and must be real folders (a symlink inside the output folder is refused, not followed).
class OutputDir {
 public:
  /// Creates `dir` (and its parents) when missing. Throws ToolError naming the folder when it cannot be
  /// created or exists as something other than a folder.
  explicit OutputDir(std::filesystem::path dir);

  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }

  /// The path `name` stands for inside the folder. Throws ToolError naming `name` and the problem when a
  /// component is not a plain file name.
  [[nodiscard]] std::filesystem::path resolve(std::string_view name) const;

  /// Writes `bytes` to `name` (resolve) atomically, creating subfolders. Returns the file's path. Throws
  /// ToolError naming the file and the system's reason when it cannot be written.
  std::filesystem::path write(std::string_view name, std::string_view bytes) const;

  /// Encodes `image` in the format of `name`'s extension (cv::imencode, `params` as for cv::imwrite) and
  /// writes it as write() does.
  std::filesystem::path writeImage(std::string_view name, const cv::Mat& image,
                                   const std::vector<int>& params = {}) const;

 private:
  std::filesystem::path dir_;
};

/// Writes `bytes` to `path` atomically (a temporary file beside it, then a rename), for an output named
/// on the command line itself (`--report FILE`). Throws ToolError naming the file when it fails.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace fidpose::tools
