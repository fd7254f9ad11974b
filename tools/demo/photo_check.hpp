// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dict/dictionary.hpp"
#include "tools/common/pipeline/truth_match.hpp"

namespace fidpose::tools {

/// What a photograph is expected to show (tests/data/real/expected.json).
struct PhotoExpectation {
  DictionaryId dictionary = DictionaryId::DICT_6X6_250;
  std::vector<LabelledQuad> markers;
};

/// The expectations of a folder of photographs, by file name.
struct PhotoExpectations {
  double tolerance_px = 1.0;  ///< per coordinate
  std::map<std::string, PhotoExpectation> images;
};

/// Reads expected.json ({"tolerance_px", "images": {NAME: {"dictionary", "markers": [{"id", "corners"}]}}}).
/// Throws ToolError naming the file and the problem.
PhotoExpectations readPhotoExpectations(const std::filesystem::path& path);

/// A photograph's detections compared with its expectation.
struct PhotoCheck {
  int expected = 0;               ///< expected markers
  int found_expected = 0;         ///< of them found with the right id
  int unexpected = 0;             ///< detections matching no expected marker
  double max_coord_dev_px = 0.0;  ///< largest |x| or |y| difference over matched corners
  bool passed = false;  ///< every expected marker found, nothing else, every coordinate within tolerance
};

/// Compares `found` with `expectation` (match by id and nearest centre).
PhotoCheck checkPhoto(const PhotoExpectation& expectation, const std::vector<LabelledQuad>& found,
                      double tolerance_px);

}  // namespace fidpose::tools
