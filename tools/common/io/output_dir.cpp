// SPDX-License-Identifier: Apache-2.0
#include "tools/common/io/output_dir.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "text/file_name.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {
namespace {

std::string systemReason(int error_number) { return std::strerror(error_number); }

/// Creates the folder `dir` when missing; refuses anything at that path that is not a real folder.
void makeFolder(const std::filesystem::path& dir) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return;
    throw ToolError(
        "'" + dir.string() +
        "': " + (S_ISLNK(st.st_mode) ? "is a symbolic link, not a folder" : "exists and is not a folder"));
  }
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST)
    throw ToolError("'" + dir.string() + "': cannot create the folder: " + systemReason(errno));
}

std::filesystem::path temporaryBeside(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  std::string name = ".";  // hidden, and never a name an output can have (fileNameProblem)
  name.append(path.filename().string());
  name.append(".tmp-");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(counter++));
  return path.parent_path() / name;
}

}  // namespace

OutputDir::OutputDir(std::filesystem::path dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw ToolError("the output folder is an empty path");
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec && !std::filesystem::is_directory(dir_))
    throw ToolError("'" + dir_.string() + "': cannot create the folder: " + ec.message());
  if (!std::filesystem::is_directory(dir_, ec))
    throw ToolError("'" + dir_.string() + "': exists and is not a folder");
}

std::filesystem::path OutputDir::resolve(std::string_view name) const {
  std::filesystem::path out = dir_;
  std::size_t begin = 0;
  while (true) {
    const std::size_t slash = name.find('/', begin);
    const std::string_view part =
        name.substr(begin, slash == std::string_view::npos ? name.npos : slash - begin);
    if (const char* problem = fileNameProblem(part)) {
      throw ToolError("output name '" + std::string(name) + "': '" + std::string(part) + "' " + problem +
                      " (an output file name must be plain: no '..', no leading dot, no control bytes)");
    }
    out /= std::string(part);
    if (slash == std::string_view::npos) return out;
    begin = slash + 1;
  }
}

std::filesystem::path OutputDir::write(std::string_view name, std::string_view bytes) const {
  const std::filesystem::path path = resolve(name);
  for (std::filesystem::path folder = dir_; const auto& part : path.lexically_relative(dir_).parent_path()) {
    folder /= part;
    makeFolder(folder);
  }
  writeFileAtomically(path, bytes);
  return path;
}

std::filesystem::path OutputDir::writeImage(std::string_view name, const cv::Mat& image,
                                            const std::vector<int>& params) const {
  const std::filesystem::path target = resolve(name);
  std::vector<std::uint8_t> encoded;
  bool ok = false;
  try {
    ok = cv::imencode(target.extension().string(), image, encoded, params);
  } catch (const cv::Exception& e) {
    throw ToolError("'" + target.string() + "': cannot encode the image (" + e.msg + ")");
  }
  if (!ok) throw ToolError("'" + target.string() + "': cannot encode the image");
  return write(name, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw ToolError("'" + path.string() + "': is a folder, not a file");
  const std::filesystem::path temp = temporaryBeside(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw ToolError("'" + path.string() + "': cannot write: " + systemReason(errno));
  std::size_t done = 0;
  int error_number = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_number = n < 0 ? errno : EIO;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && error_number == 0) error_number = errno;
  if (error_number == 0 && ::rename(temp.c_str(), path.c_str()) != 0) error_number = errno;
  if (error_number != 0) {
    ::unlink(temp.c_str());
    throw ToolError("'" + path.string() + "': cannot write: " + systemReason(error_number));
  }
}

}  // namespace fidpose::tools
