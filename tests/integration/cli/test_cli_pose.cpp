// SPDX-License-Identifier: Apache-2.0
// fidpose detect with --camera, --marker-length and --map: poses on the tutorial photograph, the target pose
// of a rendered board against its truth, and clear errors for bad calibration files, image sizes and maps.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include <Eigen/Cholesky>
#include <opencv2/imgcodecs.hpp>

#include "cli_runner.hpp"
#include "geometry/pose.hpp"
#include "geometry/pose_error.hpp"
#include "geometry/rotation_conversions.hpp"
#include "map/grid_board.hpp"
#include "map/map_yaml.hpp"
#include "sim/renderer.hpp"

using fidpose::test::jsonLines;
using fidpose::test::lines;
using fidpose::test::realDir;
using fidpose::test::runFidpose;
using fidpose::test::writeFile;
using fidpose::tools::JsonValue;

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

std::string tutorialCamera() { return (realDir() / "tutorial_camera_params.yml").string(); }
std::string tutorialPhoto() { return (realDir() / "singlemarkersoriginal.jpg").string(); }

/// A pose object of the JSON output: q_wxyz, t, cov.
struct JsonPose {
  fidpose::Pose T = fidpose::Pose::Identity();
  Mat6 cov = Mat6::Zero();
};

JsonPose readPose(const JsonValue& v) {
  REQUIRE(v.isObject());
  REQUIRE(v["q_wxyz"].size() == 4);
  REQUIRE(v["t"].size() == 3);
  REQUIRE(v["cov"].size() == 36);
  Eigen::Vector4d q;
  for (std::size_t i = 0; i < 4; ++i) q[static_cast<Eigen::Index>(i)] = v["q_wxyz"][i].asNumber();
  CHECK(q.norm() == Approx(1.0).margin(1e-8));
  JsonPose p;
  p.T.linear() = fidpose::rotationFromQuaternionWxyz(q);
  for (std::size_t i = 0; i < 3; ++i) p.T.translation()[static_cast<Eigen::Index>(i)] = v["t"][i].asNumber();
  for (std::size_t i = 0; i < 36; ++i)
    p.cov(static_cast<Eigen::Index>(i / 6), static_cast<Eigen::Index>(i % 6)) = v["cov"][i].asNumber();
  return p;
}

/// Finite values, a symmetric positive-definite covariance and the origin in front of the camera.
void checkPlausible(const JsonPose& p) {
  CHECK(p.T.matrix().allFinite());
  CHECK(p.cov.allFinite());
  CHECK((p.cov - p.cov.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * p.cov.cwiseAbs().maxCoeff());
  const Eigen::LLT<Mat6> llt(p.cov);
  CHECK(llt.info() == Eigen::Success);
  CHECK(p.T.translation().z() > 0.0);
}

/// A rendered 3x4 board of DICT_6X6_250 markers (ids 0..11, 50 mm, 20 mm gaps) at a known pose, a marker
/// that is not on the board, the map file and a calibration file with the image size (1280x960, f = 1000 px,
/// radial distortion k1, k2).
struct BoardScene {
  std::filesystem::path image, map, camera;
  fidpose::Pose T_C_T = fidpose::Pose::Identity();
  fidpose::MarkerMap board;
};

BoardScene renderBoard(const std::filesystem::path& dir, double k1 = 0.0, double k2 = 0.0) {
  BoardScene s;
  REQUIRE(s.board.init(64).ok());
  REQUIRE(fidpose::makeGridBoard(3, 4, 0.05, 0.02, fidpose::DictionaryId::DICT_6X6_250, 0, &s.board).ok());
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.45, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  s.T_C_T = fidpose::makePose(R, Eigen::Vector3d(-0.04, 0.02, 0.65));

  fidpose::PinholeRadtan camera = fidpose::PinholeRadtan::ideal(1280, 960, 1000.0);
  camera.dist[0] = k1;
  camera.dist[1] = k2;
  fidpose::Scene scene;
  scene.background.kind = fidpose::BackgroundKind::kUniform;
  scene.background.a = 0.55;
  for (std::size_t i = 0; i < s.board.size(); ++i) {
    fidpose::MarkerItem item;
    item.dictionary = fidpose::DictionaryId::DICT_6X6_250;
    item.id = s.board.marker(i).id;
    item.side_m = s.board.marker(i).side_m;
    item.T_C_M = s.T_C_T * s.board.poseT(i);
    scene.markers.push_back(item);
  }
  fidpose::MarkerItem stranger;  // id 100: detected, but not part of the map
  stranger.dictionary = fidpose::DictionaryId::DICT_6X6_250;
  stranger.id = 100;
  stranger.side_m = 0.05;
  stranger.T_C_M = fidpose::makePose(R, Eigen::Vector3d(0.22, -0.12, 0.7));
  scene.markers.push_back(stranger);

  fidpose::Renderer renderer;
  REQUIRE(renderer.init({}).ok());
  fidpose::SensorParams sensor;
  sensor.noise_sigma = 2.0;
  sensor.blur_sigma_px = 0.6;
  cv::Mat grey(camera.height, camera.width, CV_8UC1);
  const fidpose::ImageViewMut out{grey.ptr<std::uint8_t>(0), grey.cols, grey.rows,
                                  static_cast<std::ptrdiff_t>(grey.step[0])};
  REQUIRE(renderer.render(scene, camera, sensor, 17, out).ok());
  for (const auto& t : renderer.truth()) REQUIRE(t.visible);

  s.image = dir / "board.png";
  REQUIRE(cv::imwrite(s.image.string(), grey));
  s.map = dir / "board_map.yml";
  writeFile(s.map, fidpose::formatMarkerMap(s.board));
  s.camera = dir / "board_camera.yml";
  char text[512];
  std::snprintf(text, sizeof text,
                "%%YAML:1.0\nimage_width: %d\nimage_height: %d\ncamera_matrix: !!opencv-matrix\n  rows: 3\n"
                "  cols: 3\n  dt: d\n  data: [%.17g, 0, %.17g, 0, %.17g, %.17g, 0, 0, 1]\n"
                "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: d\n"
                "  data: [%.17g, %.17g, 0, 0, 0]\n",
                camera.width, camera.height, camera.fx, camera.cx, camera.fy, camera.cy, camera.dist[0],
                camera.dist[1]);
  writeFile(s.camera, text);
  return s;
}

}  // namespace

TEST_CASE("detect --camera --marker-length gives plausible poses on the tutorial photograph", "[cli][pose]") {
  SECTION("JSON: every marker has a finite pose in front of the camera with a positive-definite covariance") {
    const auto result = runFidpose(
        {"detect", "--json", "--camera", tutorialCamera(), "--marker-length", "0.05", tutorialPhoto()});
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    const auto json = jsonLines(result.out);
    REQUIRE(json.size() == 1);
    CHECK(json[0]["width"].asInt() == 640);
    CHECK(json[0]["height"].asInt() == 480);
    CHECK_FALSE(json[0].has("target"));
    const auto& markers = json[0]["markers"].asArray();
    REQUIRE(markers.size() == 6);
    for (const JsonValue& m : markers) {
      INFO("marker " << m["id"].asInt());
      REQUIRE(m.has("pose"));
      const JsonValue& pose = m["pose"];
      checkPlausible(readPose(pose));
      const double z = pose["t"][2].asNumber();
      CHECK(z > 0.3);  // the photograph's markers are well over 30 cm away
      CHECK(z < 3.0);
      CHECK(pose["ambiguous"].type() == JsonValue::Type::kBool);
      CHECK(pose["rms_px"].asNumber() >= 0.0);
      CHECK(pose["rms_px"].asNumber() < 1.0);
      CHECK(pose["side_m"].asNumber() == Approx(0.05));
    }
  }
  SECTION("the summary prints a pose line under each marker") {
    const auto result =
        runFidpose({"detect", "--camera", tutorialCamera(), "--marker-length", "0.05", tutorialPhoto()});
    REQUIRE(result.exit_code == 0);
    int pose_lines = 0;
    for (const std::string& line : lines(result.out))
      pose_lines += line.find("pose T_C_M: t (") != std::string::npos;
    CHECK(pose_lines == 6);
    CHECK(result.out.find(" mm") != std::string::npos);
    CHECK(result.out.find(" deg") != std::string::npos);
  }
}

TEST_CASE("detect --map on a rendered board gives the target pose within its reported uncertainty",
          "[cli][pose]") {
  const auto dir = fidpose::test::scratchDir("pose_board");
  const BoardScene scene = renderBoard(dir);
  const auto result = runFidpose({"detect", "--json", "--camera", scene.camera.string(), "--map",
                                  scene.map.string(), scene.image.string()});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 1);
  const JsonValue& line = json[0];
  REQUIRE(line.has("target"));
  const JsonValue& target = line["target"];
  REQUIRE(target.isObject());
  CHECK(target["inliers"].asInt() == 12);
  CHECK(target["matched"].asInt() == 12);
  CHECK(target["rms_px"].asNumber() < 0.5);
  // The noise model behind the covariance: no tone curve declared, and a variance factor >= 1 (1 when the
  // board fit's chi-square test passed).
  CHECK(target["tone_gamma"].asNumber() == 1.0);
  CHECK(target["variance_factor"].asNumber() >= 1.0);

  const JsonPose est = readPose(target);
  checkPlausible(est);
  const Vec6 e = fidpose::poseError(scene.T_C_T, est.T);
  CAPTURE(e.transpose(), est.cov.diagonal().cwiseSqrt().transpose());
  for (int i = 0; i < 6; ++i) CHECK(std::abs(e[i]) <= 3.0 * std::sqrt(est.cov(i, i)));
  CHECK(e.dot(est.cov.ldlt().solve(e)) < 22.46);  // inside the 99.9 % ellipsoid

  // Map markers get their pose with the map's side; the marker that is not in the map is reported
  // without one and does not count for the target.
  const auto& markers = line["markers"].asArray();
  REQUIRE(markers.size() == 13);
  int in_map = 0;
  for (const JsonValue& m : markers) {
    const int id = m["id"].asInt();
    INFO("marker " << id);
    if (id == 100) {
      CHECK_FALSE(m["in_map"].asBool());
      CHECK_FALSE(m.has("pose"));
      continue;
    }
    ++in_map;
    CHECK(m["in_map"].asBool());
    REQUIRE(m.has("pose"));
    CHECK(m["pose"]["side_m"].asNumber() == Approx(0.05));
    const JsonPose marker = readPose(m["pose"]);
    checkPlausible(marker);
    const int index = scene.board.find(fidpose::DictionaryId::DICT_6X6_250, id);
    REQUIRE(index >= 0);
    const fidpose::Pose truth = scene.T_C_T * scene.board.poseT(static_cast<std::size_t>(index));
    CHECK((marker.T.translation() - truth.translation()).norm() < 0.005);
  }
  CHECK(in_map == 12);

  SECTION("--marker-length overrides the map's side for the per-marker poses") {
    const auto again = runFidpose({"detect", "--json", "--camera", scene.camera.string(), "--map",
                                   scene.map.string(), "--marker-length", "0.1", scene.image.string()});
    REQUIRE(again.exit_code == 0);
    const auto j = jsonLines(again.out);
    REQUIRE(j.size() == 1);
    for (const JsonValue& m : j[0]["markers"].asArray()) {
      REQUIRE(m.has("pose"));
      CHECK(m["pose"]["side_m"].asNumber() == Approx(0.1));
    }
    CHECK(j[0]["target"]["inliers"].asInt() == 12);
  }
  SECTION("with lens distortion the target pose is still close to the truth") {
    // Under distortion the marker sides are curved in the image while the detector fits straight lines,
    // which shifts the corners by a few hundredths of a pixel: more than the sigma the detector reports on
    // this clean render, so the check here is in physical units rather than in sigmas.
    const auto distorted_dir = fidpose::test::scratchDir("pose_board_distorted");
    const BoardScene distorted = renderBoard(distorted_dir, -0.08, 0.02);
    const auto r = runFidpose({"detect", "--json", "--camera", distorted.camera.string(), "--map",
                               distorted.map.string(), distorted.image.string()});
    REQUIRE(r.exit_code == 0);
    const auto j = jsonLines(r.out);
    REQUIRE(j.size() == 1);
    CHECK(j[0]["target"]["inliers"].asInt() == 12);
    const Vec6 d = fidpose::poseError(distorted.T_C_T, readPose(j[0]["target"]).T);
    CAPTURE(d.transpose());
    CHECK(d.head<3>().norm() < 0.5e-3);
    CHECK(d.tail<3>().norm() < 0.05 * M_PI / 180.0);
  }
  SECTION("the summary prints the target pose in mm and degrees") {
    const auto text = runFidpose(
        {"detect", "--camera", scene.camera.string(), "--map", scene.map.string(), scene.image.string()});
    REQUIRE(text.exit_code == 0);
    CHECK(text.out.find("target T_C_T: t (") != std::string::npos);
    CHECK(text.out.find("12 of 12 map markers") != std::string::npos);
    CHECK(text.out.find("(not in the map)") != std::string::npos);
  }
}

TEST_CASE("bad calibration files, image sizes and maps give one clear error and a non-zero exit",
          "[cli][pose]") {
  const auto dir = fidpose::test::scratchDir("pose_errors");
  SECTION("a missing calibration file: one line naming it, no image processed") {
    const auto missing = (dir / "no_such_camera.yml").string();
    const auto result =
        runFidpose({"detect", "--json", "--camera", missing, "--marker-length", "0.05", tutorialPhoto()});
    CHECK(result.exit_code == 1);
    CHECK(result.out.empty());
    const auto err = lines(result.err);
    REQUIRE(err.size() == 1);
    CHECK(err[0].find("no_such_camera.yml") != std::string::npos);
  }
  SECTION("a malformed calibration file: the line and the field") {
    const auto bad = dir / "bad_camera.yml";
    writeFile(bad,
              "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
              "  data: [600, 0, 320, 0, -600, 240, 0, 0, 1]\n");
    const auto result = runFidpose({"detect", "--camera", bad.string(), tutorialPhoto()});
    CHECK(result.exit_code == 1);
    CHECK(result.out.empty());
    const auto err = lines(result.err);
    REQUIRE(err.size() == 1);
    CHECK(err[0].find("bad_camera.yml") != std::string::npos);
    CHECK(err[0].find("line 6") != std::string::npos);
    CHECK(err[0].find("fy") != std::string::npos);
  }
  SECTION("an image whose size does not match the calibration is an error for that image") {
    std::ifstream in(tutorialCamera());
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto sized = dir / "camera_640x480.yml";
    writeFile(sized, text + "image_width: 640\nimage_height: 480\n");
    const auto large = dir / "large.png";
    REQUIRE(cv::imwrite(large.string(), cv::Mat(960, 1280, CV_8UC1, cv::Scalar(128))));
    const auto result = runFidpose({"detect", "--json", "--camera", sized.string(), "--marker-length", "0.05",
                                    large.string(), tutorialPhoto()});
    CHECK(result.exit_code == 1);
    const auto err = lines(result.err);
    REQUIRE(err.size() == 1);
    CHECK(err[0].find("large.png") != std::string::npos);
    CHECK(err[0].find("1280x960") != std::string::npos);
    CHECK(err[0].find("640x480") != std::string::npos);
    const auto json = jsonLines(result.out);  // the image of the right size is still processed
    REQUIRE(json.size() == 1);
    CHECK(json[0]["markers"].size() == 6);
    CHECK(json[0]["markers"][0].has("pose"));
  }
  SECTION("a malformed map: the parser's line and field") {
    const auto bad_map = dir / "bad_map.yml";
    writeFile(
        bad_map,
        "fidpose_map: 1\nname: board\nversion: 0\nmarkers:\n"
        "  - {id: 3, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}\n"
        "  - {id: 4, dictionary: DICT_6X6_250, side_m: -0.05, t_m: [0.1, 0, 0], q_wxyz: [1, 0, 0, 0]}\n");
    const auto result =
        runFidpose({"detect", "--camera", tutorialCamera(), "--map", bad_map.string(), tutorialPhoto()});
    CHECK(result.exit_code == 1);
    CHECK(result.out.empty());
    const auto err = lines(result.err);
    REQUIRE(err.size() == 1);
    CHECK(err[0].find("bad_map.yml") != std::string::npos);
    CHECK(err[0].find("line 6") != std::string::npos);
    CHECK(err[0].find("side_m") != std::string::npos);
  }
  SECTION("--marker-length or --map without --camera, or a bad length, is a usage error") {
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"detect", "--marker-length", "0.05", tutorialPhoto()},
             {"detect", "--map", "board.yml", tutorialPhoto()},
             {"detect", "--camera", tutorialCamera(), "--marker-length", "-0.05", tutorialPhoto()},
             {"detect", "--camera", tutorialCamera(), "--marker-length", "5cm", tutorialPhoto()}}) {
      const auto result = runFidpose(args);
      INFO(args[1] << " " << args[2]);
      CHECK(result.exit_code == 2);
      CHECK(result.out.empty());
      CHECK(lines(result.err).size() == 1);
    }
  }
}

TEST_CASE("bench --pose runs the pose section alone and writes its rows as JSON lines", "[cli][pose]") {
  // A smoke test of the output's shape: benchmarks are not tests, so no time is asserted.
  const auto result = runFidpose({"bench", "--pose", "--problems", "20", "--json"});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  const auto json = jsonLines(result.out);
  int rows = 0, targets = 0;
  for (const JsonValue& line : json) {
    if (line.has("p3p_ns_per_solve")) CHECK(line["p3p_ns_per_solve"].asNumber() > 0.0);
    if (line.has("row")) FAIL("the detector section ran");
    if (line.has("pose_row")) {
      ++rows;
      const JsonValue& r = line["pose_row"];
      CHECK(r["problems"].asInt() == 20);
      CHECK(r["failures"].asInt() == 0);
      CHECK(r["t_err_mm_median"].asNumber() >= 0.0);
      CHECK(r["has_covariance"].asBool() == (r["method"].asString() == "fidpose"));
    }
    if (line.has("pose_targets")) targets = static_cast<int>(line["pose_targets"].size());
  }
  CHECK(rows == 8);
  CHECK(targets >= 8);
  CHECK(result.err.find("target pose: P3P ns per solve") != std::string::npos);
}

TEST_CASE("bench --p3p runs the P3P section alone: fidpose and OpenCV's solvers on the same problems",
          "[cli][pose]") {
  // The shape of the output and what the noiseless problems guarantee; no time is asserted.
  const auto result = runFidpose({"bench", "--p3p", "--solves", "2000", "--json"});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  std::vector<std::string> methods;
  for (const JsonValue& line : jsonLines(result.out)) {
    if (line.has("row") || line.has("pose_row")) FAIL("another section ran");
    if (!line.has("p3p_row")) continue;
    const JsonValue& r = line["p3p_row"];
    methods.push_back(r["method"].asString());
    CHECK(r["solves"].asInt() == 2000);
    CHECK(r["ns_per_solve"].asNumber() > 0.0);
    if (methods.back() == "fidpose") {
      // Every problem has the truth among its at most four solutions.
      CHECK(r["truth_found"].asNumber() == Approx(1.0));
      CHECK(r["solutions_per_solve"].asNumber() >= 1.0);
      CHECK(r["solutions_per_solve"].asNumber() <= 4.0);
      CHECK(r["time_ratio"].asNumber() == Approx(1.0));
    }
  }
  CHECK(methods == std::vector<std::string>{"fidpose", "opencv-p3p", "opencv-ap3p"});
  CHECK(result.err.find("ns/solve") != std::string::npos);
}

TEST_CASE("bench --chains runs the imaging-chain section alone: fidpose and OpenCV on the same frames",
          "[cli][pose]") {
  // The shape of the output on two conditions of a few poses; no time and no honesty figure is asserted
  // here (tests/unit/estimate/test_imaging_chains.cpp checks the harness, docs/imaging_chains.md the
  // matrix).
  const auto result = runFidpose({"bench", "--chains", "--poses", "3", "--realisations", "1", "--only",
                                  "jpeg quality 9", "--jobs", "2", "--json"});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  std::vector<std::string> cells;
  int summaries = 0;
  for (const JsonValue& line : jsonLines(result.out)) {
    if (line.has("row") || line.has("pose_row") || line.has("mc_row")) FAIL("another section ran");
    if (line.has("chain_summary")) {
      ++summaries;
      CHECK(line["chain_summary"]["cells"].asInt() == 4);
      CHECK(line["chain_summary"]["poses"].asInt() == 3);
      continue;
    }
    if (!line.has("chain_row")) continue;
    const JsonValue& r = line["chain_row"];
    cells.push_back(r["condition"].asString() + "/" + r["target"].asString());
    CHECK(r["trials"].asInt() == 3);
    CHECK(r["estimated"].asInt() <= 3);
    CHECK(r["by_size"].size() == 4);
    int binned = 0;
    for (std::size_t b = 0; b < r["by_size"].size(); ++b) binned += r["by_size"][b]["corners"].asInt();
    CHECK(binned == r["corners"].asInt());
  }
  CHECK(summaries == 1);
  CHECK(cells == std::vector<std::string>{"jpeg quality 95/single", "jpeg quality 95/board",
                                          "jpeg quality 90/single", "jpeg quality 90/board"});
  CHECK(result.err.find("| condition | target |") != std::string::npos);

  const auto none = runFidpose({"bench", "--chains", "--only", "no such condition"});
  CHECK(none.exit_code == 2);
  CHECK(none.err.find("no such condition") != std::string::npos);
}
