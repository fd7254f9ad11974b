// SPDX-License-Identifier: Apache-2.0
// Pins the bit layout and the rotation convention against markers drawn by OpenCV 5.1.0
// (testdata/markers/<DICT>_id<N>.png: 10 px per cell, one-cell black border, 20 px white margin).
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dict/dictionary.hpp"
#include "support/test_paths.hpp"
#include "unit/dict/dict_test_util.hpp"

namespace fidpose {
namespace {

constexpr int kCellPx = 10;
constexpr int kMarginPx = 20;

struct MarkerFile {
  std::filesystem::path path;
  const Dictionary* dict = nullptr;
  int id = -1;
};

// Every "<DICT>_id<N>.png" of the marker folder whose <DICT> is a known dictionary name.
std::vector<MarkerFile> markerFiles() {
  std::vector<MarkerFile> files;
  const std::filesystem::path dir = fidpose::test::testDataDir() / "markers";
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string stem = entry.path().stem().string();
    const auto at = stem.rfind("_id");
    if (entry.path().extension() != ".png" || at == std::string::npos) continue;
    MarkerFile f{entry.path(), findDictionary(stem.substr(0, at)), std::stoi(stem.substr(at + 3))};
    if (f.dict != nullptr) files.push_back(f);
  }
  return files;
}

// The (n+2)^2 grid read at the cell centres of a marker image, 1 = white (grey >= 128).
std::vector<std::uint8_t> sampleCells(const cv::Mat& image, int n) {
  const int side = n + 2;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(side * side));
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      const int y = kMarginPx + r * kCellPx + kCellPx / 2;
      const int x = kMarginPx + c * kCellPx + kCellPx / 2;
      cells[static_cast<std::size_t>(r * side + c)] = image.at<std::uint8_t>(y, x) >= 128 ? 1 : 0;
    }
  }
  return cells;
}

// The grid turned by quarter turns the way cv::rotate turns the image (numpy rot90 for k = 1).
cv::Mat quarterTurns(const cv::Mat& image, int k) {
  if (k == 0) return image.clone();
  cv::Mat out;
  const cv::RotateFlags flag = k == 1   ? cv::ROTATE_90_COUNTERCLOCKWISE
                               : k == 2 ? cv::ROTATE_180
                                        : cv::ROTATE_90_CLOCKWISE;
  cv::rotate(image, out, flag);
  return out;
}

}  // namespace

TEST_CASE("OpenCV-drawn markers read back as markerCells() and decode in all four quarter turns", "[dict]") {
  const std::vector<MarkerFile> files = markerFiles();
  REQUIRE(files.size() == 88);  // ids 0, 1, middle and last of each of the 22 dictionaries
  std::set<int> dicts_seen;
  for (const MarkerFile& f : files) dicts_seen.insert(static_cast<int>(f.dict->id));
  CHECK(dicts_seen.size() == kDictionaryCount);

  std::array<DictionaryMatcher, kDictionaryCount> matchers;
  for (int i = 0; i < kDictionaryCount; ++i) {
    REQUIRE(matchers[i].init(dictionary(static_cast<DictionaryId>(i))).ok());
  }

  for (const MarkerFile& f : files) {
    INFO(f.path.filename().string());
    const cv::Mat image = cv::imread(f.path.string(), cv::IMREAD_GRAYSCALE);
    REQUIRE_FALSE(image.empty());
    const int n = f.dict->marker_size;
    const int side_px = (n + 2) * kCellPx + 2 * kMarginPx;
    REQUIRE(image.cols == side_px);
    REQUIRE(image.rows == side_px);
    REQUIRE(f.id >= 0);
    REQUIRE(f.id < f.dict->marker_count);

    std::vector<std::uint8_t> expected(static_cast<std::size_t>((n + 2) * (n + 2)));
    markerCells(*f.dict, f.id, expected.data());
    const auto rot = test::rotations(f.dict->codes[f.id], n);
    const DictionaryMatcher& m = matchers[static_cast<int>(f.dict->id)];

    for (int k = 0; k < 4; ++k) {
      INFO("quarter turns " << k);
      const std::vector<std::uint8_t> cells = sampleCells(quarterTurns(image, k), n);
      if (k == 0) CHECK(cells == expected);
      const std::uint64_t code = codeFromCells(cells.data(), n);
      // The turned image is rot90(code, k): pins rotateCode90 against cv::rotate.
      CHECK(code == rot[k]);
      const auto hit = m.match(code);
      REQUIRE(hit.has_value());
      CHECK(hit->id == f.id);
      CHECK(hit->distance == 0);
      // A rotation-symmetric marker (only in ARUCO_ORIGINAL) reports the lowest rotation with that grid.
      int want_rotation = k;
      for (int r = 0; r < k; ++r) {
        if (rot[r] == rot[k]) {
          want_rotation = r;
          break;
        }
      }
      CHECK(hit->rotation == want_rotation);
    }
  }
}

}  // namespace fidpose
