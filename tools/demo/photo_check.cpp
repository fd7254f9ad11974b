// SPDX-License-Identifier: Apache-2.0
#include "tools/demo/photo_check.hpp"

#include <algorithm>
#include <cmath>

#include "detect/quad_fit.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/json_value.hpp"

namespace fidpose::tools {

PhotoExpectations readPhotoExpectations(const std::filesystem::path& path) {
  const JsonValue doc = readJsonFile(path.string());
  PhotoExpectations out;
  try {
    if (doc.has("tolerance_px")) out.tolerance_px = doc["tolerance_px"].asNumber();
    for (const auto& [name, image] : doc["images"].asObject()) {
      PhotoExpectation expectation;
      const std::string& dict_name = image["dictionary"].asString();
      const Dictionary* dict = findDictionary(dict_name);
      if (dict == nullptr) throw ToolError("unknown dictionary '" + dict_name + "' for " + name);
      expectation.dictionary = dict->id;
      for (const JsonValue& m : image["markers"].asArray()) {
        LabelledQuad quad;
        quad.id = m["id"].asInt();
        if (m["corners"].size() != 4)
          throw ToolError("marker " + std::to_string(quad.id) + " of " + name + " does not have 4 corners");
        for (std::size_t k = 0; k < 4; ++k) {
          quad.corners[k] = {m["corners"][k][0].asNumber(), m["corners"][k][1].asNumber()};
        }
        expectation.markers.push_back(quad);
      }
      out.images[name] = expectation;
    }
  } catch (const ToolError& e) {
    throw ToolError(path.string() + ": " + e.what());
  }
  return out;
}

PhotoCheck checkPhoto(const PhotoExpectation& expectation, const std::vector<LabelledQuad>& found,
                      double tolerance_px) {
  const MatchScore score = matchToTruth(expectation.markers, found);
  PhotoCheck check;
  check.expected = score.truth_markers;
  check.found_expected = score.matched;
  check.unexpected = score.false_positives;
  // The largest per-coordinate deviation of a matched corner: the tolerance is stated per coordinate.
  for (const LabelledQuad& e : expectation.markers) {
    for (const LabelledQuad& f : found) {
      if (f.id != e.id) continue;
      const MatchScore one = matchToTruth({e}, {f});
      if (one.matched == 0) continue;
      // The reference holds OpenCV's pixel-level corners (contour vertices, half a pixel inside the edges
      // where fidpose's corners lie): compare in that convention.
      Point2 contour_convention[4];
      if (!offsetQuad(f.corners.data(), -0.5, contour_convention)) continue;
      for (std::size_t k = 0; k < 4; ++k) {
        check.max_coord_dev_px =
            std::max({check.max_coord_dev_px, std::abs(contour_convention[k].x - e.corners[k].x),
                      std::abs(contour_convention[k].y - e.corners[k].y)});
      }
    }
  }
  check.passed = check.found_expected == check.expected && check.unexpected == 0 &&
                 check.max_coord_dev_px <= tolerance_px;
  return check;
}

}  // namespace fidpose::tools
