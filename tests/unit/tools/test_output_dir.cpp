// SPDX-License-Identifier: Apache-2.0
// OutputDir (tools/common/io/output_dir.hpp): files only inside the output folder, each written whole.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/output_dir.hpp"

namespace fs = std::filesystem;
using fidpose::tools::OutputDir;
using fidpose::tools::ToolError;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("fidpose_output_dir_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("OutputDir writes plain names and relative paths inside its folder", "[tools][output_dir]") {
  const fs::path dir = freshDir("plain");
  const OutputDir out(dir / "deep" / "er");
  CHECK(fs::is_directory(dir / "deep" / "er"));
  CHECK(out.write("target.map.yaml", "a: 1\n") == dir / "deep" / "er" / "target.map.yaml");
  CHECK(readAll(dir / "deep" / "er" / "target.map.yaml") == "a: 1\n");
  out.write("a/b/x.png.overlay.png", "bytes");
  CHECK(readAll(dir / "deep" / "er" / "a" / "b" / "x.png.overlay.png") == "bytes");
  out.write("target.map.yaml", "b: 2\n");  // replaced whole, no temporary left behind
  CHECK(readAll(dir / "deep" / "er" / "target.map.yaml") == "b: 2\n");
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) files += entry.is_regular_file() ? 1 : 0;
  CHECK(files == 2);
}

TEST_CASE("OutputDir refuses names that would leave the folder or hide a file", "[tools][output_dir]") {
  const fs::path dir = freshDir("refused");
  const OutputDir out(dir / "out");
  for (const std::string name : {"../../../x", "/tmp/x", "a/../../x", ".hidden", "", "a//b", "a\nb", "x/"}) {
    INFO("name '" << name << "'");
    CHECK_THROWS_AS(out.write(name, "x"), ToolError);
  }
  CHECK_FALSE(fs::exists(dir / "x"));
  CHECK(fs::is_empty(dir / "out"));
  try {
    out.write("../x", "x");
  } catch (const ToolError& e) {
    CHECK(std::string(e.what()).find("'../x'") != std::string::npos);
    CHECK(std::string(e.what()).find("starts with a dot") != std::string::npos);
  }
}

TEST_CASE("OutputDir does not follow a symlink inside the output folder", "[tools][output_dir]") {
  const fs::path dir = freshDir("symlink");
  const OutputDir out(dir / "out");
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", dir / "out" / "link");
  CHECK_THROWS_AS(out.write("link/x.txt", "x"), ToolError);
  CHECK(fs::is_empty(dir / "elsewhere"));
  // A symlink at the file's own name is replaced by the file, its target untouched.
  std::ofstream(dir / "elsewhere" / "kept.txt") << "kept";
  fs::create_symlink(dir / "elsewhere" / "kept.txt", dir / "out" / "file.txt");
  out.write("file.txt", "new");
  CHECK(readAll(dir / "elsewhere" / "kept.txt") == "kept");
  CHECK(fs::is_regular_file(fs::symlink_status(dir / "out" / "file.txt")));
}

TEST_CASE("OutputDir names the folder when it cannot be made", "[tools][output_dir]") {
  const fs::path dir = freshDir("blocked");
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "a file";
  try {
    const OutputDir out(dir / "file");
    FAIL("a file taken as the output folder");
  } catch (const ToolError& e) {
    CHECK(std::string(e.what()).find((dir / "file").string()) != std::string::npos);
  }
  if (::geteuid() != 0) {
    fs::create_directories(dir / "readonly");
    fs::permissions(dir / "readonly", fs::perms::owner_read | fs::perms::owner_exec);
    const OutputDir out(dir / "readonly");
    CHECK_THROWS_WITH(out.write("x.txt", "x"), Catch::Contains("Permission denied"));
  }
}
