// SPDX-License-Identifier: Apache-2.0
// fidpose detect on hostile inputs: overlays that would land on the inputs or on each other, images too
// large to decode, truncated files, 16-bit data of fewer bits, maps of other dictionaries, file names
// that are not UTF-8, failed poses and files that are not regular files. Every input is made here.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_runner.hpp"
#include "support/test_paths.hpp"
#include "text/utf8.hpp"

using fidpose::test::jsonLines;
using fidpose::test::lines;
using fidpose::test::readFile;
using fidpose::test::realDir;
using fidpose::test::runFidpose;
using fidpose::test::scratchDir;
using fidpose::test::writeFile;
using fidpose::tools::JsonValue;

namespace fs = std::filesystem;

namespace {

fs::path photo17() { return realDir() / "choriginal.jpg"; }  // 17 DICT_6X6_250 markers
fs::path photo6() { return realDir() / "singlemarkersoriginal.jpg"; }

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The regular files under `dir`, relative to it, sorted.
std::vector<std::string> filesUnder(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) out.push_back(entry.path().lexically_relative(dir).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

/// One PNG chunk: length, type, data, CRC.
std::string pngChunk(const std::string& type, const std::string& data) {
  return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc32(type + data));
}

/// A PNG signature and an IHDR of `width` x `height` (8-bit grey), then the start of an IDAT only: the
/// header of a huge image in a few dozen bytes.
std::string forgedHugePng(std::uint32_t width, std::uint32_t height) {
  std::string ihdr = be32(width) + be32(height);
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + pngChunk("IHDR", ihdr) + be32(1u << 20) + "IDAT\x78\x9c";
}

/// The number of markers `detect --json` finds in `image`, and its one JSON line.
JsonValue detectJson(const std::vector<std::string>& extra, const std::string& image) {
  std::vector<std::string> args{"detect", "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back(image);
  const auto result = runFidpose(args);
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 1);
  return json[0];
}

}  // namespace

TEST_CASE("detect --draw refuses a folder holding the inputs (the overlays overwrote the input images)",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_draw_inplace");
  const fs::path in = dir / "inplace";
  fs::create_directories(in);
  fs::copy_file(photo17(), in / "x.jpg");
  fs::copy_file(photo6(), in / "y.png");
  const std::string x_before = readFile(in / "x.jpg");
  const std::string y_before = readFile(in / "y.png");

  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"detect", in.string(), "--draw", in.string()},
           {"detect", (in / "x.jpg").string(), "--draw", in.string()},
           {"detect", in.string(), "--draw", (in / "sub").string()},
           {"detect", (in / "y.png").string(), "--draw", dir.string()},
           {"detect", (dir / "." / "inplace").string(), "--draw", (in / ".." / "inplace").string()}}) {
    INFO(args[1] << " --draw " << args[3]);
    const auto result = runFidpose(args);
    CHECK(result.exit_code == 2);
    const auto err = lines(result.err);
    REQUIRE(err.size() == 1);
    CHECK(contains(err[0], "--draw"));
    CHECK(contains(err[0], "input"));
    CHECK(result.out.empty());  // refused before any image was read
  }
  CHECK(readFile(in / "x.jpg") == x_before);
  CHECK(readFile(in / "y.png") == y_before);
  CHECK(filesUnder(in) == std::vector<std::string>{"x.jpg", "y.png"});  // no overlay, no "sub" folder

  // A folder beside the inputs is fine.
  const auto ok = runFidpose({"detect", in.string(), "--draw", (dir / "out").string()});
  CHECK(ok.exit_code == 0);
  CHECK(filesUnder(dir / "out").size() == 2);
}

TEST_CASE("detect --draw gives every input its own overlay (same stems silently overwrote one file)",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_draw_names");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  fs::copy_file(photo17(), dir / "a" / "x.jpg");
  cv::imwrite((dir / "a" / "x.png").string(), cv::imread(photo6().string()));
  cv::imwrite((dir / "b" / "x.png").string(), cv::imread(photo17().string()));
  const fs::path out = dir / "out";

  // Relative inputs, run from the scratch folder through a shell-free absolute path would be longer;
  // absolute inputs keep their path without the root.
  const auto result =
      runFidpose({"detect", (dir / "a").string(), (dir / "b").string(), "--draw", out.string()});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  const std::string rel = dir.relative_path().string();
  const std::vector<std::string> expected{rel + "/a/x.jpg.png", rel + "/a/x.png.png", rel + "/b/x.png.png"};
  CHECK(filesUnder(out) == expected);
  // Each overlay is its own input's: sizes and content differ between a/x.png (6 markers) and b/x.png.
  const cv::Mat ax = cv::imread((out / expected[1]).string());
  const cv::Mat bx = cv::imread((out / expected[2]).string());
  REQUIRE_FALSE(ax.empty());
  REQUIRE_FALSE(bx.empty());
  CHECK(cv::norm(ax, bx, cv::NORM_L1) > 0.0);

  // The same file given twice (and through its folder): one overlay each, none replaced.
  const fs::path out2 = dir / "out2";
  const auto twice = runFidpose({"detect", (dir / "b" / "x.png").string(), (dir / "b").string(),
                                 (dir / "b" / "." / "x.png").string(), "--draw", out2.string()});
  REQUIRE(twice.exit_code == 0);
  CHECK(filesUnder(out2) ==
        std::vector<std::string>{rel + "/b/x.png.png", rel + "/b/x.png~2.png", rel + "/b/x.png~3.png"});
}

TEST_CASE("detect refuses a 30000 x 30000 PNG from its header, undecoded (too large, decoded in full before)",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_huge");
  const fs::path huge = dir / "huge.png";
  writeFile(huge, forgedHugePng(30000, 30000));
  CHECK(fs::file_size(huge) < 100);
  const fs::path huger = dir / "huger.png";
  writeFile(huger, forgedHugePng(100000, 100000));
  const fs::path wide = dir / "wide.png";
  writeFile(wide, forgedHugePng(20000, 10));

  for (const fs::path& path : {huge, huger, wide}) {
    const auto result = runFidpose({"detect", "--json", path.string()});
    CHECK(result.exit_code == 1);
    CHECK(result.out.empty());
    const auto err = lines(result.err);
    REQUIRE(err.size() == 1);
    INFO(err[0]);
    CHECK(contains(err[0], path.string()));
    CHECK(contains(err[0], "image too large"));
    CHECK(contains(err[0], "limit 16384 x 16384"));
    CHECK_FALSE(contains(err[0], "Assertion"));
  }
  CHECK(contains(runFidpose({"detect", huge.string()}).err, "image too large: 30000 x 30000"));
  CHECK(contains(runFidpose({"detect", huger.string()}).err, "image too large: 100000 x 100000"));
}

TEST_CASE("detect reports a truncated JPEG or PNG (premature end was suppressed, half the markers, exit 0)",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_truncated");
  const std::string whole = readFile(photo17());
  const fs::path cut = dir / "cut45.jpg";
  writeFile(cut, whole.substr(0, whole.size() * 45 / 100));

  SECTION("text: a warning line naming the file; the partial image is still detected in") {
    const auto result = runFidpose({"detect", cut.string()});
    CHECK(result.exit_code == 0);
    const auto err = lines(result.err);
    REQUIRE(err.size() == 1);
    CHECK(contains(err[0], "warning"));
    CHECK(contains(err[0], cut.string()));
    CHECK(contains(err[0], "truncated"));
    CHECK(contains(result.out, "1 image"));
  }
  SECTION("JSON: the line's warnings name the truncation; a whole file has none") {
    const JsonValue line = detectJson({}, cut.string());
    REQUIRE(line.has("warnings"));
    REQUIRE(line["warnings"].size() == 1);
    CHECK(contains(line["warnings"][0].asString(), "truncated"));
    CHECK(line["markers"].size() < 17);
    const JsonValue good = detectJson({}, photo17().string());
    CHECK_FALSE(good.has("warnings"));
    CHECK(good["markers"].size() == 17);
  }
  SECTION("a JPEG whose last bytes are cut, and a PNG without its IEND chunk") {
    const fs::path tail = dir / "tail.jpg";
    writeFile(tail, whole.substr(0, whole.size() - 2));  // only the end-of-image marker gone
    const JsonValue line = detectJson({}, tail.string());
    REQUIRE(line.has("warnings"));
    CHECK(contains(line["warnings"][0].asString(), "end-of-image"));

    std::vector<std::uint8_t> png;
    REQUIRE(cv::imencode(".png", cv::imread(photo6().string(), cv::IMREAD_GRAYSCALE), png));
    const std::string png_bytes(png.begin(), png.end());
    const fs::path no_end = dir / "no_iend.png";
    writeFile(no_end, png_bytes.substr(0, png_bytes.size() - 12));  // the 12-byte IEND chunk removed
    const JsonValue png_line = detectJson({}, no_end.string());
    REQUIRE(png_line.has("warnings"));
    CHECK(contains(png_line["warnings"][0].asString(), "IEND"));

    const fs::path half = dir / "half.png";
    writeFile(half, png_bytes.substr(0, png_bytes.size() / 2));
    const auto r = runFidpose({"detect", "--json", half.string()});
    CHECK(r.exit_code == 1);
    CHECK(contains(r.err, half.string()));
    CHECK(contains(r.err, "truncated"));
  }
}

TEST_CASE(
    "detect scales 16-bit images by their significant bits (12-bit data was scaled by 1/257, 0 markers)",
    "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_bits");
  const cv::Mat grey = cv::imread(photo17().string(), cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(grey.empty());
  cv::Mat twelve;
  grey.convertTo(twelve, CV_16U, 4095.0 / 255.0);  // 12-bit data in a 16-bit file
  const fs::path path = dir / "twelve.png";
  REQUIRE(cv::imwrite(path.string(), twelve));

  SECTION("without sBIT: the image's maximum gives 12 bits, with a warning") {
    const JsonValue line = detectJson({}, path.string());
    CHECK(line["significant_bits"].asInt() == 12);
    CHECK(line["significant_bits_source"].asString() == "image maximum");
    REQUIRE(line.has("warnings"));
    CHECK(contains(line["warnings"][0].asString(), "12 significant bits"));
    CHECK(line["markers"].size() == 17);
    const auto text = runFidpose({"detect", path.string()});
    CHECK(contains(text.err, "warning"));
    CHECK(contains(text.err, path.string()));
  }
  SECTION("--bits 16 keeps the old scaling (and finds nothing); --bits 12 finds them all") {
    const JsonValue sixteen = detectJson({"--bits", "16"}, path.string());
    CHECK(sixteen["significant_bits"].asInt() == 16);
    CHECK(sixteen["significant_bits_source"].asString() == "--bits");
    CHECK(sixteen["markers"].size() == 0);
    CHECK(detectJson({"--bits", "12"}, path.string())["markers"].size() == 17);
    for (const std::string bad : {"0", "17", "x", "12.5"}) {
      CHECK(runFidpose({"detect", "--bits", bad, path.string()}).exit_code == 2);
    }
  }
  SECTION("a PNG's sBIT chunk gives the count") {
    const std::string bytes = readFile(path);
    const std::size_t after_ihdr = 8 + 12 + 13;
    const std::string with_sbit =
        bytes.substr(0, after_ihdr) + pngChunk("sBIT", "\x0c") + bytes.substr(after_ihdr);
    const fs::path sbit = dir / "sbit.png";
    writeFile(sbit, with_sbit);
    const JsonValue line = detectJson({}, sbit.string());
    CHECK(line["significant_bits"].asInt() == 12);
    CHECK(line["significant_bits_source"].asString() == "png sBIT");
    CHECK_FALSE(line.has("warnings"));
    CHECK(line["markers"].size() == 17);
  }
}

TEST_CASE(
    "detect --map searches the map's dictionaries (the Stewart scene gave 0 markers, too few map markers)",
    "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_stewart");
  const fs::path scene = fidpose::test::sourceDir() / "tools" / "sim" / "scenes" / "stewart_platform.yaml";
  const auto sim = runFidpose({"sim", scene.string(), "--out", dir.string(), "--frames", "3", "--quiet"});
  INFO(sim.err);
  REQUIRE(sim.exit_code == 0);
  const std::string camera = (dir / "camera.yaml").string();
  const std::string map = (dir / "platform.map.yaml").string();

  const auto result = runFidpose({"detect", dir.string(), "--camera", camera, "--map", map, "--json"});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 3);
  for (const JsonValue& line : json) {
    CHECK(line["markers"].size() == 3);
    for (const JsonValue& m : line["markers"].asArray()) {
      CHECK(m["dictionary"].asString() == "DICT_ARUCO_ORIGINAL");
      CHECK(m["in_map"].asBool());
    }
    CHECK(line["target"].isObject());
  }
  CHECK(result.err.empty());

  // The user's own choice stays, with a warning naming the map's dictionary.
  const auto chosen = runFidpose(
      {"detect", dir.string(), "--camera", camera, "--map", map, "--json", "--dictionary", "DICT_6X6_250"});
  const auto err = lines(chosen.err);
  REQUIRE_FALSE(err.empty());
  CHECK(contains(err[0], "warning"));
  CHECK(contains(err[0], "DICT_ARUCO_ORIGINAL"));
  for (const JsonValue& line : jsonLines(chosen.out)) CHECK(line["markers"].size() == 0);
}

TEST_CASE("detect --json stays valid for file names that are not UTF-8 (raw bytes made invalid JSON)",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_names");
  const std::string bad_name = std::string("img_\xff\xfe_\xc3(") + ".jpg";
  const std::string control_name = std::string("tab\there\x01\x7f\nline.jpg");
  fs::copy_file(photo6(), dir / bad_name);
  fs::copy_file(photo6(), dir / control_name);
  fs::copy_file(photo6(), dir / "caf\xc3\xa9.jpg");

  const auto result = runFidpose({"detect", "--json", dir.string()});
  INFO(result.err);
  REQUIRE(result.exit_code == 0);
  CHECK(fidpose::validUtf8(result.out));
  const auto json = jsonLines(result.out);  // throws on invalid JSON
  REQUIRE(json.size() == 3);
  int seen = 0;
  for (const JsonValue& line : json) {
    const std::string image = line["image"].asString();
    CHECK(line["markers"].size() == 6);
    if (contains(image, "img_")) {
      ++seen;
      CHECK(contains(image, "img_\xef\xbf\xbd\xef\xbf\xbd_\xef\xbf\xbd("));  // U+FFFD for each stray byte
      REQUIRE(line.has("image_percent"));
      CHECK(contains(line["image_percent"].asString(), "img_%FF%FE_%C3(.jpg"));
    } else if (contains(image, "tab")) {
      ++seen;
      CHECK(contains(image, control_name));  // control characters escaped and read back exactly
      CHECK_FALSE(line.has("image_percent"));
    } else {
      ++seen;
      CHECK(contains(image, "caf\xc3\xa9.jpg"));  // valid UTF-8 unchanged
      CHECK_FALSE(line.has("image_percent"));
    }
  }
  CHECK(seen == 3);
}

TEST_CASE("detect gives a reason with every null pose (pose null without a reason for k1 = -50)",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_null_pose");
  // The camera of the report, k1 = -50, folds inside the image: it is now refused when read.
  const fs::path folding = dir / "k1_minus_50.yml";
  writeFile(folding,
            "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
            "   data: [ 628.158, 0., 324.099, 0., 628.156, 260.908, 0., 0., 1. ]\n"
            "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
            "   data: [ -50., 0., 0., 0., 0. ]\n");
  const auto refused = runFidpose(
      {"detect", "--json", "--camera", folding.string(), "--marker-length", "0.05", photo17().string()});
  CHECK(refused.exit_code != 0);
  CHECK(contains(refused.err, "not invertible over the image"));
  // A pose that fails for a reason of its own: a map of markers the photograph does not hold.
  const fs::path map = dir / "absent.map.yaml";
  writeFile(
      map,
      "fidpose_map: 1\nname: absent\nversion: 1\nmarkers:\n"
      "  - {id: 200, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0, 0, 0], q_wxyz: [1, 0, 0, 0]}\n"
      "  - {id: 201, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0.1, 0, 0], q_wxyz: [1, 0, 0, 0]}\n");
  const fs::path camera = realDir() / "tutorial_camera_params.yml";
  const auto result = runFidpose({"detect", "--json", "--camera", camera.string(), "--map", map.string(),
                                  "--marker-length", "0.05", photo17().string()});
  INFO(result.err);
  const auto json = jsonLines(result.out);
  REQUIRE(json.size() == 1);
  REQUIRE(json[0].has("target"));
  CHECK(json[0]["target"].isNull());
  REQUIRE(json[0].has("target_error"));
  CHECK_FALSE(json[0]["target_error"].asString().empty());
  REQUIRE(json[0]["markers"].size() == 17);
  for (const JsonValue& m : json[0]["markers"].asArray()) {
    REQUIRE(m.has("pose"));
    if (m["pose"].isNull()) {
      REQUIRE(m.has("pose_error"));
      CHECK_FALSE(m["pose_error"].asString().empty());
    }
  }
  const auto text =
      runFidpose({"detect", "--camera", camera.string(), "--map", map.string(), photo17().string()});
  CHECK(contains(text.out, "target: none ("));
}

TEST_CASE("detect names the real cause for a folder, FIFO, symlink loop or unreadable file given as an image",
          "[cli][hostile]") {
  const fs::path dir = scratchDir("hostile_kinds");
  const fs::path folder = dir / "folder.png";
  fs::create_directories(folder / "inner");
  const fs::path fifo = dir / "fifo.png";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const fs::path loop = dir / "loop.png";
  fs::create_symlink("loop.png", loop);
  const fs::path locked = dir / "locked.png";
  fs::copy_file(photo6(), locked);
  fs::permissions(locked, fs::perms::none);
  fs::copy_file(photo6(), dir / "good.jpg");

  SECTION("each given on the command line") {
    const auto f = runFidpose({"detect", fifo.string()});  // returns: a FIFO is never opened for reading
    CHECK(f.exit_code == 1);
    CHECK(contains(f.err, "'" + fifo.string() + "' is not a regular file (it is a FIFO)"));
    const auto l = runFidpose({"detect", loop.string()});
    CHECK(l.exit_code == 1);
    CHECK(contains(l.err, loop.string() + "': too many levels of symbolic links"));
  }
  SECTION("found inside an input folder: each named, the good image still detected in") {
    const auto result = runFidpose({"detect", "--json", dir.string()});
    CHECK(result.exit_code == 1);
    const auto json = jsonLines(result.out);
    const std::size_t readable = ::geteuid() == 0 ? 2 : 1;  // root reads a file of mode 000
    REQUIRE(json.size() == readable);
    CHECK(contains(result.err, "'" + folder.string() + "' is not a regular file (it is a folder)"));
    CHECK(contains(result.err, "'" + fifo.string() + "' is not a regular file (it is a FIFO)"));
    CHECK(contains(result.err, loop.string() + "': too many levels of symbolic links"));
    if (::geteuid() != 0) CHECK(contains(result.err, locked.string() + "': Permission denied"));
    CHECK_FALSE(contains(result.err, "cannot decode"));
  }
  fs::permissions(locked, fs::perms::owner_all);
}
