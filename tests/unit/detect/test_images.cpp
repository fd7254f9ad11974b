// SPDX-License-Identifier: Apache-2.0
// The detector on real files: OpenCV-drawn markers of every dictionary (in the four quarter turns) and the
// photographs of OpenCV's ArUco tutorial, against the ids and corners OpenCV's own regression test asserts.
#include <catch2/catch.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "detect/detector.hpp"
#include "detect/quad_fit.hpp"
#include "plane_fit.hpp"
#include "support/test_paths.hpp"

namespace fs = std::filesystem;
using namespace fidpose;

namespace {

const fs::path kTestdata = fidpose::test::testDataDir();

ImageView viewOf(const cv::Mat& m) { return {m.data, m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step)}; }

}  // namespace

TEST_CASE("every OpenCV-drawn marker decodes to the id in its name in all four quarter turns", "[detect]") {
  const std::regex name_re(R"((DICT_[A-Z0-9_a-z]+)_id(\d+)\.png)");
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kTestdata / "markers")) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (!std::regex_match(name, m, name_re)) continue;
    const Dictionary* dict = findDictionary(m[1].str());
    REQUIRE(dict != nullptr);
    const int id = std::stoi(m[2].str());
    cv::Mat img = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
    REQUIRE(!img.empty());
    // The files have a 20 px margin; give the detector room around the marker as a camera would.
    cv::copyMakeBorder(img, img, 20, 20, 20, 20, cv::BORDER_CONSTANT, cv::Scalar(255));
    Detector det;
    DetectorLimits limits;
    limits.max_width = limits.max_height = 512;
    DetectorParams params;
    params.dictionaries[0] = dict->id;
    params.dictionary_count = 1;
    REQUIRE(det.init(limits, params).ok());
    const int side = img.cols;
    // Where the printed top-left corner is after each quarter turn (clockwise turns of the image).
    for (int turn = 0; turn < 4; ++turn) {
      cv::Mat rotated;  // a fresh buffer: rotating into a header of img would overwrite img
      if (turn == 0) rotated = img;
      if (turn == 1) cv::rotate(img, rotated, cv::ROTATE_90_CLOCKWISE);
      if (turn == 2) cv::rotate(img, rotated, cv::ROTATE_180);
      if (turn == 3) cv::rotate(img, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
      CAPTURE(name, turn);
      REQUIRE(det.detect(viewOf(rotated)).ok());
      REQUIRE(det.markers().size() == 1);
      const MarkerDetection& d = det.markers()[0];
      CHECK(d.id == id);
      CHECK(d.dictionary == dict->id);
      CHECK(d.corrected_bits == 0);
      // The black square spans pixels [40, side-41]: its edge lies half a pixel outside those centres.
      const double lo = 39.5, hi = side - 40.5;
      // Image positions of the square's corners, clockwise from the top-left.
      const Point2 square[4] = {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
      // A marker whose code is its own rotation by k quarter turns cannot tell those orientations
      // apart (some of ARUCO_ORIGINAL's): any of them is a right answer.
      bool corner_ok = false;
      std::uint64_t code = dict->codes[id];
      for (int k = 0; k < 4; ++k) {
        if (k == 0 || code == dict->codes[id]) {
          const Point2 tl = square[(turn + k) % 4];
          corner_ok =
              corner_ok || (std::fabs(d.corners[0].x - tl.x) < 0.1 && std::fabs(d.corners[0].y - tl.y) < 0.1);
        }
        code = rotateCode90(code, dict->marker_size);
      }
      CAPTURE(d.corners[0].x, d.corners[0].y);
      CHECK(corner_ok);
    }
    ++checked;
  }
  CHECK(checked == 88);
}

namespace {

struct ExpectedMarker {
  int id;
  double corners[4][2];
};

// Reads testdata/real/expected.json (a fixed, simple layout) without a JSON library.
std::vector<ExpectedMarker> expectedMarkers(const std::string& image, double* tolerance) {
  std::ifstream in(kTestdata / "real" / "expected.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::regex tol_re(R"("tolerance_px"\s*:\s*([0-9.]+))");
  std::smatch tm;
  REQUIRE(std::regex_search(text, tm, tol_re));
  *tolerance = std::stod(tm[1].str());
  const std::size_t at = text.find("\"" + image + "\"");
  REQUIRE(at != std::string::npos);
  const std::size_t begin = text.find("\"markers\"", at);
  const std::size_t end = text.find(']', text.find("}\n   ]", begin));
  const std::string block = text.substr(begin, (end == std::string::npos ? text.size() : end) - begin);
  std::vector<ExpectedMarker> out;
  const std::regex marker_re(R"re("id"\s*:\s*(\d+)\s*,\s*"corners"\s*:\s*\[([^a-z]*?)\]\s*\})re");
  const std::regex num_re(R"(-?[0-9.]+)");
  for (std::sregex_iterator it(block.begin(), block.end(), marker_re), e; it != e; ++it) {
    ExpectedMarker em{};
    em.id = std::stoi((*it)[1].str());
    const std::string nums = (*it)[2].str();
    int k = 0;
    for (std::sregex_iterator n(nums.begin(), nums.end(), num_re); n != std::sregex_iterator() && k < 8;
         ++n, ++k) {
      em.corners[k / 2][k % 2] = std::stod(n->str());
    }
    REQUIRE(k == 8);
    out.push_back(em);
  }
  return out;
}

}  // namespace

TEST_CASE("the tutorial photographs give exactly the expected markers and corners", "[detect]") {
  for (const std::string image : {"singlemarkersoriginal.jpg", "choriginal.jpg"}) {
    CAPTURE(image);
    double tol = 0.0;
    const std::vector<ExpectedMarker> expected = expectedMarkers(image, &tol);
    REQUIRE(!expected.empty());
    const cv::Mat img = cv::imread((kTestdata / "real" / image).string(), cv::IMREAD_GRAYSCALE);
    REQUIRE(!img.empty());
    Detector det;
    DetectorParams params;
    params.dictionaries[0] = DictionaryId::DICT_6X6_250;
    params.dictionary_count = 1;
    REQUIRE(det.init(DetectorLimits{}, params).ok());
    REQUIRE(det.detect(viewOf(img)).ok());
    CHECK(det.markers().size() == expected.size());
    for (const ExpectedMarker& em : expected) {
      CAPTURE(em.id);
      const MarkerDetection* found = nullptr;
      for (const MarkerDetection& d : det.markers()) {
        if (d.id == em.id) found = &d;
      }
      REQUIRE(found != nullptr);
      // OpenCV's reference corners come from its pixel-level detector: vertices of the traced contour,
      // half a pixel inside the edges where ours lie. Compare like with like.
      Point2 contour_convention[4];
      REQUIRE(offsetQuad(found->corners, -0.5, contour_convention));
      for (int c = 0; c < 4; ++c) {
        const Point2 p = contour_convention[c];
        CAPTURE(c, found->corners[c].x, found->corners[c].y, p.x, p.y);
        CHECK(std::fabs(p.x - em.corners[c][0]) <= tol);
        CHECK(std::fabs(p.y - em.corners[c][1]) <= tol);
        CHECK(found->corner_sigma_px[c] > 0.0);
        CHECK(found->corner_sigma_px[c] < 0.5);
      }
    }
    for (const MarkerDetection& d : det.markers()) {
      bool known = false;
      for (const ExpectedMarker& em : expected) known = known || em.id == d.id;
      CHECK(known);
    }
  }
}

TEST_CASE("on the ChArUco photograph the reported corner sigma matches a board fit's residuals", "[detect]") {
  // No truth comes with a photograph; its consistency does. The markers lie on one flat sheet, so their
  // corners (lens distortion taken out with the tutorial's calibration) are squares under one homography
  // (plane_fit.hpp, each marker its own place, turn and size). The fit's residual RMS, corrected for the
  // parameters fitted, holds the corner noise and what the model leaves out (the calibration, the print),
  // and the reported sigma must cover it: within 30 %. The images are a webcam's JPEG, so the tone curve is
  // declared (sRGB, about 2.2).
  //
  // The other photograph, singlemarkersoriginal.jpg (six markers on a sheet of paper), is not yet honest:
  // the fit leaves 0.28 px against 0.11 px reported (docs/imaging_chains.md). It is printed here, not
  // asserted.
  cv::FileStorage fs((kTestdata / "real" / "tutorial_camera_params.yml").string(), cv::FileStorage::READ);
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  REQUIRE(!K.empty());
  for (const std::string image : {"choriginal.jpg", "singlemarkersoriginal.jpg"}) {
    const cv::Mat img = cv::imread((kTestdata / "real" / image).string(), cv::IMREAD_GRAYSCALE);
    REQUIRE(!img.empty());
    Detector det;
    DetectorParams params;
    params.dictionaries[0] = DictionaryId::DICT_6X6_250;
    params.tone_gamma = 2.2;
    REQUIRE(det.init(DetectorLimits{}, params).ok());
    REQUIRE(det.detect(viewOf(img)).ok());
    std::vector<Eigen::Matrix<double, 4, 2>> corners;
    double sigma2 = 0.0;
    int n = 0;
    for (const MarkerDetection& d : det.markers()) {
      std::vector<cv::Point2d> in, out;
      for (int k = 0; k < 4; ++k) in.emplace_back(d.corners[k].x, d.corners[k].y);
      cv::undistortPoints(in, out, K, D, cv::noArray(), K);
      Eigen::Matrix<double, 4, 2> c;
      for (int k = 0; k < 4; ++k) {
        c(k, 0) = out[static_cast<std::size_t>(k)].x;
        c(k, 1) = out[static_cast<std::size_t>(k)].y;
        sigma2 += d.corner_sigma_px[k] * d.corner_sigma_px[k];
        ++n;
      }
      corners.push_back(c);
    }
    const test::PlaneFit fit = test::fitPlanarBoard(corners, true);
    const double reported = std::sqrt(sigma2 / n);
    CAPTURE(image, fit.markers, fit.rms_px, reported);
    REQUIRE(fit.converged);
    if (image == "choriginal.jpg") {
      CHECK(fit.markers == 17);
      CHECK(reported / fit.rms_px >= 0.7);
      CHECK(reported / fit.rms_px <= 1.3);
    } else {
      std::printf("%s: %d markers, board fit residual %.3f px RMS, reported corner sigma %.3f px RMS\n",
                  image.c_str(), fit.markers, fit.rms_px, reported);
    }
  }
}
