// SPDX-License-Identifier: Apache-2.0
// Every YAML file of the repository (configs, scenes, maps, calibrations, test data, fuzz seeds) read by
// the project's reader and, independently, by OpenCV's cv::FileStorage, which has a YAML parser of its own:
// the two trees must agree key by key, item by item and value by value.
#include <opencv2/core.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_paths.hpp"
#include "text/yaml.hpp"

namespace fs = std::filesystem;
using fidpose::YamlNode;

namespace {

std::vector<fs::path> yamlFiles() {
  std::vector<fs::path> files;
  const fs::path root = fidpose::test::sourceDir();
  for (const char* top : {"firmware", "platform", "src", "tools", "tests", "docs"}) {
    if (!fs::exists(root / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      // The hostile corpus is built not to read (test_cli_hostile_corpus.cpp runs the readers over it).
      if (entry.path().parent_path() == root / "tests" / "data" / "hostile") continue;
      const std::string ext = entry.path().extension().string();
      if (entry.is_regular_file() && (ext == ".yaml" || ext == ".yml")) files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The source lines of the file being compared, and how many scalars were compared or passed over.
struct Source {
  std::vector<std::string> lines;
  int compared = 0;
  int commented = 0;
};

/// True when a plain scalar is followed on its line by a comment. cv::FileStorage keeps such a comment as
/// part of an unquoted scalar (its reader's departure from YAML), so that OpenCV reads
/// `paced: true  # ...` as the text "true  # ...".
bool commentFollows(const YamlNode& node, const Source& source) {
  if (node.quoted || node.line < 1 || node.line > static_cast<int>(source.lines.size())) return false;
  const std::string& line = source.lines[static_cast<std::size_t>(node.line - 1)];
  const std::size_t end = line.find(node.text, static_cast<std::size_t>(node.column - 1));
  if (end == std::string::npos) return false;
  const std::size_t next = line.find_first_not_of(' ', end + node.text.size());
  return next != std::string::npos && next > end + node.text.size() && line[next] == '#';
}

/// Compares our node with OpenCV's, appending the first difference (with its key path) to `diff`.
void compare(const YamlNode& ours, const cv::FileNode& theirs, const std::string& path, Source* source,
             std::string* diff) {
  if (!diff->empty()) return;
  switch (ours.kind) {
    case YamlNode::Kind::kMapping: {
      if (!theirs.isMap() || theirs.size() != ours.entries.size()) {
        *diff = path + ": a mapping of " + std::to_string(ours.entries.size()) + " keys, OpenCV sees " +
                std::to_string(theirs.size()) + " (type " + std::to_string(theirs.type()) + ")";
        return;
      }
      for (const fidpose::YamlEntry& e : ours.entries) {
        compare(e.value, theirs[e.key], path + "." + e.key, source, diff);
      }
      return;
    }
    case YamlNode::Kind::kSequence: {
      if (!theirs.isSeq() || theirs.size() != ours.items.size()) {
        *diff = path + ": a sequence of " + std::to_string(ours.items.size()) + ", OpenCV sees " +
                std::to_string(theirs.size());
        return;
      }
      for (std::size_t i = 0; i < ours.items.size(); ++i) {
        compare(ours.items[i], theirs[static_cast<int>(i)], path + "[" + std::to_string(i) + "]", source,
                diff);
      }
      return;
    }
    case YamlNode::Kind::kNull:
      if (!(theirs.isNone() || (theirs.isString() && theirs.string().empty())))
        *diff = path + ": null, not for OpenCV";
      return;
    case YamlNode::Kind::kScalar: break;
  }
  if (commentFollows(ours, *source)) {
    // OpenCV's reading starts with the value, or is not comparable (a comment holding ": " reads as a key).
    if (theirs.isString() && theirs.string().rfind(ours.text, 0) != 0) {
      *diff =
          path + ": the text '" + ours.text + "' before a comment, OpenCV reads '" + theirs.string() + "'";
    }
    ++source->commented;
    return;
  }
  ++source->compared;
  double v = 0.0;
  if (fidpose::scalarToDouble(ours, &v)) {
    if (!(theirs.isInt() || theirs.isReal()) || static_cast<double>(theirs) != v) {
      *diff = path + ": the number " + ours.text + ", OpenCV reads " +
              (theirs.isString() ? "'" + theirs.string() + "'" : std::to_string(static_cast<double>(theirs)));
    }
    return;
  }
  if (!theirs.isString() || theirs.string() != ours.text) {
    *diff = path + ": the text '" + ours.text + "', OpenCV reads " +
            (theirs.isString() ? "'" + theirs.string() + "'" : "type " + std::to_string(theirs.type()));
  }
}

}  // namespace

TEST_CASE("every YAML file of the repository reads, and as OpenCV's own parser reads it",
          "[text][yaml][files]") {
  const std::vector<fs::path> files = yamlFiles();
  // The configs, scenes, calibrations and test data that exist today; the check is not silently empty.
  REQUIRE(files.size() >= 25);
  int compared = 0;
  int commented = 0;
  for (const fs::path& file : files) {
    INFO(file.string());
    std::string text = slurp(file);
    YamlNode ours;
    const fidpose::ParseError e = fidpose::parseYaml(text, &ours);
    INFO(e.message);
    REQUIRE(e.ok());
    REQUIRE(ours.isMapping());
    // cv::FileStorage recognises YAML in memory by its header; files without one get OpenCV's.
    if (text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n" + text;
    cv::FileStorage theirs(text,
                           cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    REQUIRE(theirs.isOpened());
    Source source;
    std::istringstream lines(slurp(file));
    for (std::string line; std::getline(lines, line);) source.lines.push_back(line);
    std::string diff;
    compare(ours, theirs.root(), file.filename().string(), &source, &diff);
    compared += source.compared;
    commented += source.commented;
    INFO(diff);
    CHECK(diff.empty());
  }
  // Most values are compared; those before a trailing comment only in part.
  INFO(compared << " scalars compared, " << commented << " before a comment");
  CHECK(compared > 5 * commented);
}
