// SPDX-License-Identifier: Apache-2.0
#include "tools/detect/detect_command.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <system_error>

#include "platform/clock/monotonic_clock.hpp"
#include "tools/common/cli/args.hpp"
#include "tools/common/cli/dictionary_list.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/common/io/image_io.hpp"
#include "tools/common/io/output_dir.hpp"
#include "tools/common/pipeline/host_detector.hpp"
#include "tools/common/pipeline/overlay.hpp"
#include "tools/common/pipeline/pose_stage.hpp"
#include "tools/detect/detect_report.hpp"
#include "tools/detect/input_frames.hpp"

namespace fidpose::tools {

namespace {

constexpr const char* kUsage =
    R"(usage: fidpose detect [--dictionary NAME[,NAME...]] [--dots] [--draw OUTDIR] [--json] [--bits N]
                     [--tone-gamma G] [--camera FILE [--marker-length M] [--map FILE]] INPUT...

Detects fiducial markers in images, folders of images (their image files, sorted by name) and videos
(every frame).

  --dictionary NAMES  comma-separated OpenCV dictionary names searched in one pass (at most 4),
                      e.g. DICT_6X6_250,DICT_APRILTAG_36h11; default DICT_6X6_250, or with --map the
                      dictionaries (and dot markers) of the map's markers
  --dots              also detect dot markers (a square frame with k internal dots, reported with
                      dictionary "DOTS" and id k); with --dots and no --dictionary only dot markers
  --draw OUTDIR       write an overlay per image into OUTDIR: outline, corner 0 marked in red, id. Each
                      overlay is named after the image's path as given (a folder input's path + the file
                      name), without its root, "." and ".." parts, + ".png": a/x.jpg -> OUTDIR/a/x.jpg.png,
                      /data/b/x.png -> OUTDIR/data/b/x.png.png; a video frame k: OUTDIR/v.mp4_f<k, 6
                      digits>.png. Bytes that cannot be in a file name become '_', a leading dot '_'; a
                      name already written in the run gets "~2", "~3"... before ".png", so no overlay
                      replaces another. Each file is written atomically. OUTDIR must not be an input
                      folder, inside one, or hold an input (refused before anything is read or written)
  --json              one JSON line per image: {"image", ["image_percent",] ["frame",] "width", "height",
                      ["significant_bits", "significant_bits_source",] "time_ms", "markers": [{"id",
                      "dictionary", "corners", "corner_sigma_px", "margin"}], ["warnings"]}
  --bits N            significant bits (1..16) of 16-bit images: values 0..2^N-1 are scaled to 0..255.
                      Without it, a PNG's sBIT chunk gives the count, else the image's largest value
                      (the fewest bits, 8..16, that hold it: 12-bit data in a 16-bit file gives 12, with a
                      warning). 8-bit images are used as they are
  --tone-gamma G      the camera's tone curve, out = in^(1/G) (0.2..5; default 1, linear; sRGB and most
                      webcams' and phones' JPEG are close to 2.2): the corners are fitted in linear
                      intensity. Under an undeclared tone curve the fitted edges sit towards the dark
                      side by most of a blur sigma, far outside the reported corner sigma
  --camera FILE       camera calibration (OpenCV FileStorage or ROS camera_info YAML); needed for poses.
                      Each image must have the calibration's size; a file without a size takes the
                      image's. The corner refinement then takes the lens distortion out (sides fitted
                      as straight lines of the undistorted image; corners still in pixels)
  --marker-length M   side of the markers' black square, metres: a pose per marker, T_C_M. In --json
                      each marker gains "pose": {"q_wxyz", "t", "cov", "ambiguous", "rms_px", "side_m"}
                      (null, with "pose_error": the reason, when the estimate failed)
  --map FILE          marker map of the target (map/marker_map_format.md): the target's pose T_C_T,
                      "target": {"q_wxyz", "t", "cov", "inliers", "matched", "rms_px", "tone_gamma",
                      "variance_factor"} per image (null, with "target_error", when there is none;
                      variance_factor > 1: the fit's chi-square test failed and the corners'
                      covariances were scaled by it), "in_map" per marker; markers of the
                      map get their pose with the map's side unless --marker-length is given.
                      Detections of ids not in the map are reported but not used for the target.
                      Without --dictionary and --dots, the map's dictionaries (at most 4) and its dot
                      markers are searched; with them, a warning names what the map uses and is not
                      searched
  -h, --help          this text

Corners are in OpenCV's order (top-left, top-right, bottom-right, bottom-left of the marker as printed)
and pixel convention (the centre of pixel (0,0) at (0,0)). time_ms is the wall time of detection alone,
from the grey image in memory to the final list; decoding and grey conversion are not included.
The detector is created once, sized for the first image (at least 2208x1242), and created anew with
larger limits (outside the timed part) only when a later image is larger.

Poses: metres, q_wxyz a unit quaternion (w >= 0) of R_C_M / R_C_T, t the marker's / target's origin in
the camera frame. "cov" holds the 36 entries (row-major) of the 6x6 covariance, order [x y z rx ry rz]:
position error t_true - t_hat in the camera frame (m^2), then the rotation vector of R_true * R_hat^T in
the camera frame (rad^2). "ambiguous": the two planar solutions of a single marker cannot be told apart.
"pose_time_ms" is the wall time of all pose estimates of the image. Without --json, poses are printed in
millimetres and Z-Y-X angles in degrees.

Inputs: only regular files are opened (a folder, FIFO, device or symlink loop given or found where an
image is expected is an error naming it). The header of a PNG, JPEG, BMP, PNM or TIFF file is read
before decoding: an image larger than the detector's largest (16384 x 16384) is refused undecoded
("image too large"); other formats are checked once decoded. A truncated or damaged file (PNG: no IEND
chunk or a chunk's CRC wrong; JPEG: no end-of-image marker; BMP, PNM: fewer bytes than the header says)
that still decodes is detected in as far as the decoder got, with a warning: on stderr, and in --json in
the line's "warnings"; one that does not decode is an error. JSON strings are valid UTF-8: bytes of a
file name that are not UTF-8 become U+FFFD in "image", and "image_percent" then holds the exact name
percent-encoded (every byte outside printable ASCII, and '%', as %HH).

A calibration or map file that cannot be read or parsed is one error line and exit status 1 before any
image is processed. Each unreadable or unsupported input, and each image whose size does not match the
calibration, gives one error line on stderr; the other inputs are still processed and the exit status is
1. Warnings do not change the exit status. Usage errors exit with 2.
)";

DetectorParams paramsFromArgs(const ParsedArgs& args) {
  DetectorParams params;
  params.detect_dots = args.has("dots");
  if (const std::optional<double> gamma = args.number("tone-gamma", 0.2, 5.0)) params.tone_gamma = *gamma;
  std::vector<DictionaryId> ids;
  if (const auto list = args.value("dictionary")) {
    ids = parseDictionaryList(*list);
  } else if (!params.detect_dots) {
    ids = {DictionaryId::DICT_6X6_250};
  }
  params.dictionary_count = static_cast<int>(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) params.dictionaries[i] = ids[i];
  return params;
}

void warn(const std::string& message) {
  std::cout.flush();
  std::cerr << "fidpose detect: warning: " << message << '\n';
}

bool searches(const DetectorParams& params, DictionaryId id) {
  for (int i = 0; i < params.dictionary_count; ++i) {
    if (params.dictionaries[i] == id) return true;
  }
  return false;
}

/// With a map: without --dictionary and --dots, the map's dictionaries (in the order they first appear,
/// at most kMaxDictionariesPerPass) and its dot markers are searched; with either option the user's
/// choice stays, and a warning names what the map uses but is not searched.
void fitParamsToMap(const MarkerMap& map, const std::string& map_path, bool user_chose,
                    DetectorParams* params) {
  const MapMarkerKinds kinds = mapMarkerKinds(map);
  const std::vector<DictionaryId>& used = kinds.dictionaries;
  const bool dots = kinds.dots;
  if (!user_chose && (dots || !used.empty())) {
    params->detect_dots = dots;
    params->dictionary_count = 0;
    for (const DictionaryId id : used) {
      if (params->dictionary_count < kMaxDictionariesPerPass)
        params->dictionaries[params->dictionary_count++] = id;
    }
  }
  std::string missing;
  for (const DictionaryId id : used) {
    if (!searches(*params, id)) missing += std::string(missing.empty() ? "" : ", ") + dictionary(id).name;
  }
  if (dots && !params->detect_dots)
    missing += std::string(missing.empty() ? "" : ", ") + "dot markers (--dots)";
  if (!missing.empty()) {
    warn("the map " + map_path + " uses " + missing + ", not searched" +
         (user_chose ? " (give them to --dictionary / --dots to find those markers)"
                     : " (at most " + std::to_string(kMaxDictionariesPerPass) + " dictionaries per pass)"));
  }
}

/// Whether `inner` is `outer` or lies inside it (both absolute and canonical).
bool isWithin(const std::filesystem::path& inner, const std::filesystem::path& outer) {
  const std::filesystem::path rel = inner.lexically_relative(outer);
  return !rel.empty() && *rel.begin() != "..";
}

/// Refuses a --draw folder that is an input folder, lies inside one or holds an input: the overlays
/// would be written among the inputs (and over them). Checked before anything is read or written.
void checkDrawFolder(const std::string& draw, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(fs::absolute(draw, ec), ec);
  if (ec) throw ToolError(draw + ": cannot resolve the overlay folder (" + ec.message() + ")");
  for (const std::string& input : inputs) {
    std::error_code input_ec;
    const fs::path in = fs::weakly_canonical(fs::absolute(input, input_ec), input_ec);
    if (input_ec) continue;  // the input's own error is reported when it is read
    const bool folder = fs::is_directory(in, input_ec);
    std::string problem;
    if (in == out) {
      problem = "is the input folder " + input;
    } else if (isWithin(in, out)) {
      problem = "holds the input " + input;
    } else if (folder && isWithin(out, in)) {
      problem = "is inside the input folder " + input;
    }
    if (!problem.empty()) {
      throw UsageError("--draw " + draw + " " + problem +
                       ": the overlays would be written among the inputs; give another folder");
    }
  }
}

/// The --bits value: an integer in 1..16.
std::optional<int> bitsFromArgs(const ParsedArgs& args) {
  const std::optional<std::string> text = args.value("bits");
  if (!text) return std::nullopt;
  int value = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, err] = std::from_chars(text->data(), end, value);
  if (text->empty() || err != std::errc() || ptr != end || value < 1 || value > 16) {
    throw UsageError("--bits: '" + *text + "' is not a bit count in 1..16");
  }
  return value;
}

/// The pose options, checked: --marker-length and --map need --camera; the length is a number in range.
std::optional<PoseSettings> poseSettingsFromArgs(const ParsedArgs& args) {
  const std::optional<std::string> camera = args.value("camera");
  const std::optional<std::string> length = args.value("marker-length");
  const std::optional<std::string> map = args.value("map");
  if (!camera) {
    if (length) throw UsageError("--marker-length needs --camera");
    if (map) throw UsageError("--map needs --camera");
    return std::nullopt;
  }
  PoseSettings settings;
  settings.camera_path = *camera;
  // A marker side in metres, from a tenth of a millimetre to a kilometre.
  if (length) settings.marker_length = *args.number("marker-length", 1e-4, 1e3);
  if (map) settings.map_path = *map;
  return settings;
}

int runDetect(const std::vector<std::string>& argv) {
  const ParsedArgs args(argv, {{"dictionary", true},
                               {"dots", false},
                               {"draw", true},
                               {"json", false},
                               {"bits", true},
                               {"tone-gamma", true},
                               {"camera", true},
                               {"marker-length", true},
                               {"map", true}});
  if (args.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (args.positional().empty()) throw UsageError("no INPUT given");
  DetectorParams params = paramsFromArgs(args);
  const std::optional<int> bits = bitsFromArgs(args);
  const bool json = args.has("json");
  const std::optional<PoseSettings> settings = poseSettingsFromArgs(args);
  const std::optional<std::string> draw = args.value("draw");
  if (draw) checkDrawFolder(*draw, args.positional());

  std::optional<PoseStage> pose_stage;
  if (settings) pose_stage.emplace(*settings);
  if (pose_stage && pose_stage->hasMap()) {
    fitParamsToMap(pose_stage->map(), settings->map_path, args.has("dictionary") || args.has("dots"),
                   &params);
  }
  std::optional<OutputDir> draw_dir;
  if (draw) draw_dir.emplace(*draw);
  OverlayNamer overlay_names;

  HostDetector detector(params);
  int frames = 0;
  int failed_frames = 0;
  std::size_t markers_total = 0;
  const auto report_error = [](const std::string& message) {
    std::cout.flush();
    std::cerr << "fidpose detect: error: " << message << '\n';
  };
  const auto on_frame = [&](const InputFrame& frame) {
    try {
      FrameNotes notes;
      notes.warnings = frame.warnings;
      if (frame.image.depth() == CV_16U) {
        if (bits) {
          notes.significant_bits = *bits;
          notes.bits_source = "--bits";
        } else if (frame.significant_bits > 0 && frame.significant_bits <= 16) {
          notes.significant_bits = frame.significant_bits;
          notes.bits_source = "png sBIT";
        } else {
          notes.significant_bits = significantBitsFromMaximum(frame.image);
          notes.bits_source = "image maximum";
          notes.warnings.push_back(
              frame.path + ": 16-bit image scaled from " + std::to_string(notes.significant_bits) +
              " significant bits (its largest value; the file does not say; --bits N sets it)");
        }
      }
      if (!json) {
        for (const std::string& warning : notes.warnings) warn(warning);
      }
      // The camera first: an image the calibration does not fit is not detected in at all.
      std::optional<CameraModel> camera;
      if (pose_stage) {
        camera = pose_stage->cameraFor(frame.image.cols, frame.image.rows);
        detector.setCamera(*camera);  // corners refined with the lens distortion taken out
      }
      const cv::Mat grey =
          notes.significant_bits > 0 ? toGrey(frame.image, notes.significant_bits) : toGrey(frame.image);
      const DetectionRun run = detector.detect(grey);
      std::optional<FramePoses> poses;
      double pose_time_ms = 0.0;
      if (pose_stage) {
        const std::int64_t t0 = platform::monotonicNs();
        poses = pose_stage->estimate(*camera, run.markers);
        poses->tone_gamma = params.tone_gamma;
        pose_time_ms = static_cast<double>(platform::monotonicNs() - t0) * 1e-6;
      }
      const FramePoses* poses_ptr = poses ? &*poses : nullptr;
      ++frames;
      markers_total += run.markers.size();
      if (json) {
        std::cout << detectionJsonLine(frame, run.markers, run.time_ms, poses_ptr, pose_time_ms, &notes)
                  << '\n';
      } else {
        std::cout << detectionSummary(frame, run.markers, run.time_ms, poses_ptr);
      }
      if (draw_dir) {
        cv::Mat overlay = notes.significant_bits > 0 ? toBgr(grey) : toBgr(frame.image);
        drawMarkers(overlay, run.markers);
        draw_dir->writeImage(overlay_names.nameFor(frame), overlay);
      }
    } catch (const ToolError& e) {
      // Named here because the detector's and the writer's messages do not know the input.
      std::string where = frame.path;
      if (frame.frame) where += " [frame " + std::to_string(*frame.frame) + "]";
      report_error(where + ": " + e.what());
      ++failed_frames;
    }
  };
  const int input_errors = forEachInputFrame(args.positional(), DetectorLimits::kMaxImageSide,
                                             DetectorLimits::kMaxImageSide, on_frame, report_error);
  const int errors = input_errors + failed_frames;
  if (!json) {
    std::cout << frames << " image" << (frames == 1 ? "" : "s") << ", " << markers_total << " marker"
              << (markers_total == 1 ? "" : "s") << ", " << errors << " error" << (errors == 1 ? "" : "s")
              << '\n';
  }
  std::cout.flush();
  return errors == 0 ? 0 : 1;
}

}  // namespace

const Subcommand& detectSubcommand() {
  static const Subcommand command{
      "detect", "detect markers in images, folders and videos (JSON lines, overlays)", kUsage, &runDetect};
  return command;
}

}  // namespace fidpose::tools
