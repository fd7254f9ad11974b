// SPDX-License-Identifier: Apache-2.0
// fidpose on bad inputs and bad command lines: one clear error line per problem, the good inputs still
// processed, non-zero exit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

#include "cli_runner.hpp"

using fidpose::test::jsonLines;
using fidpose::test::lines;
using fidpose::test::realDir;
using fidpose::test::runFidpose;
using fidpose::test::writeFile;

namespace {

/// The one line of `err_lines` that mentions `needle`; fails when there is not exactly one.
void requireOneLineNaming(const std::vector<std::string>& err_lines, const std::string& needle) {
  int count = 0;
  for (const std::string& line : err_lines) {
    if (line.find(needle) != std::string::npos) ++count;
  }
  INFO("error lines naming " << needle);
  CHECK(count == 1);
}

}  // namespace

TEST_CASE("bad inputs give one error line each while the good ones are reported", "[cli]") {
  const auto dir = fidpose::test::scratchDir("bad_inputs");
  const auto corrupt = dir / "corrupt.png";
  writeFile(corrupt, std::string("\x89PNG\r\n\x1a\n") + std::string(200, '\x5a'));
  const auto garbage = dir / "garbage.jpg";
  writeFile(garbage, std::string(500, '\x13'));
  const auto unsupported = dir / "notes.txt";
  writeFile(unsupported, "not an image\n");
  const auto missing = dir / "missing.png";
  const auto good = realDir() / "singlemarkersoriginal.jpg";

  const auto result = runFidpose({"detect", "--json", corrupt.string(), missing.string(), good.string(),
                                  unsupported.string(), garbage.string()});
  CHECK(result.exit_code == 1);
  const auto err = lines(result.err);
  INFO(result.err);
  CHECK(err.size() == 4);
  requireOneLineNaming(err, "corrupt.png");
  requireOneLineNaming(err, "missing.png");
  requireOneLineNaming(err, "notes.txt");
  requireOneLineNaming(err, "garbage.jpg");
  for (const std::string& line : err) CHECK(line.find("error") != std::string::npos);

  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 1);
  CHECK(json[0]["image"].asString() == good.string());
  CHECK(json[0]["markers"].size() == 6);
}

TEST_CASE("a bad file inside a folder is reported and the folder's other images processed", "[cli]") {
  const auto dir = fidpose::test::scratchDir("folder_with_bad_file");
  std::filesystem::copy_file(realDir() / "singlemarkersoriginal.jpg", dir / "b_good.jpg");
  writeFile(dir / "a_corrupt.png", "garbage bytes");
  writeFile(dir / "c_readme.txt", "skipped: not an image");
  const auto result = runFidpose({"detect", "--json", dir.string()});
  CHECK(result.exit_code == 1);
  const auto err = lines(result.err);
  REQUIRE(err.size() == 1);
  CHECK(err[0].find("a_corrupt.png") != std::string::npos);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 1);
  CHECK(json[0]["markers"].size() == 6);
}

TEST_CASE("an unknown dictionary is an error that lists the valid names", "[cli]") {
  const auto result = runFidpose(
      {"detect", "--dictionary", "DICT_6X6_250,DICT_9X9_1", (realDir() / "choriginal.jpg").string()});
  CHECK(result.exit_code == 2);
  CHECK(result.out.empty());
  const auto err = lines(result.err);
  REQUIRE(err.size() == 1);
  CHECK(err[0].find("DICT_9X9_1") != std::string::npos);
  CHECK(err[0].find("DICT_4X4_50") != std::string::npos);
  CHECK(err[0].find("DICT_APRILTAG_36h11") != std::string::npos);
  CHECK(err[0].find("DICT_ARUCO_MIP_36h12") != std::string::npos);
}

TEST_CASE("usage: help texts and command-line mistakes", "[cli]") {
  SECTION("fidpose --help lists the commands") {
    const auto result = runFidpose({"--help"});
    CHECK(result.exit_code == 0);
    for (const char* command : {"detect", "bench", "demo"})
      CHECK(result.out.find(command) != std::string::npos);
  }
  SECTION("each command has its own help") {
    for (const char* command : {"detect", "bench", "demo"}) {
      const auto result = runFidpose({command, "--help"});
      INFO(command);
      CHECK(result.exit_code == 0);
      CHECK(result.out.find(std::string("usage: fidpose ") + command) != std::string::npos);
    }
  }
  SECTION("an unknown command, an unknown option and a missing input exit with 2 and one line") {
    for (const auto& args : std::vector<std::vector<std::string>>{{"frobnicate"},
                                                                  {"detect", "--bogus", "x.png"},
                                                                  {"detect", "--json"},
                                                                  {"bench", "--frames", "zero"}}) {
      const auto result = runFidpose(args);
      INFO(args[0] << " " << (args.size() > 1 ? args[1] : ""));
      CHECK(result.exit_code == 2);
      CHECK_FALSE(result.err.empty());
      CHECK(result.out.empty());
    }
  }
}

TEST_CASE("detect --marker-length and monitor --timeout read their numbers as every option does", "[cli]") {
  const std::string photo = (realDir() / "choriginal.jpg").string();
  for (const char* bad : {"0", "-0.05", "0.05m", "inf", "nan", "", "1e999"}) {
    INFO(bad);
    const auto detect = runFidpose({"detect", "--camera", "camera.yaml", "--marker-length", bad, photo});
    CHECK(detect.exit_code == 2);
    CHECK(detect.out.empty());
    const auto err = lines(detect.err);
    REQUIRE(err.size() == 1);
    CHECK(err[0].find("--marker-length") != std::string::npos);
    CHECK(err[0].find("0.0001..1000") != std::string::npos);
  }
  for (const char* bad : {"-1", "ten", "1e999", "nan", ""}) {
    INFO(bad);
    const auto monitor = runFidpose({"monitor", "--timeout", bad});
    CHECK(monitor.exit_code == 2);
    const auto err = lines(monitor.err);
    REQUIRE(err.size() == 1);
    CHECK(err[0].find("--timeout") != std::string::npos);
  }
}

TEST_CASE("detect --tone-gamma: a number in 0.2..5, and the corners it gives on a webcam JPEG", "[cli]") {
  const std::string photo = (realDir() / "choriginal.jpg").string();
  for (const char* bad : {"0", "7", "two", "nan", ""}) {
    const auto result = runFidpose({"detect", "--tone-gamma", bad, photo});
    INFO(bad);
    CHECK(result.exit_code == 2);
    CHECK(result.out.empty());
    const auto err = lines(result.err);
    REQUIRE(err.size() == 1);
    CHECK(err[0].find("--tone-gamma") != std::string::npos);
    CHECK(err[0].find("0.2..5") != std::string::npos);
  }
  // Declared, the tone curve moves the corners of this sRGB photograph: the same 17 markers, found at
  // slightly different places.
  const auto linear = runFidpose({"detect", "--json", photo});
  const auto declared = runFidpose({"detect", "--json", "--tone-gamma", "2.2", photo});
  CHECK(linear.exit_code == 0);
  CHECK(declared.exit_code == 0);
  CHECK(linear.out.find("\"id\"") != std::string::npos);
  CHECK(std::count(linear.out.begin(), linear.out.end(), '{') ==
        std::count(declared.out.begin(), declared.out.end(), '{'));
  CHECK(linear.out != declared.out);
}
