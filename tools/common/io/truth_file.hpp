// SPDX-License-Identifier: Apache-2.0
#pragma once

// The ground-truth file of a rendered sequence (`fidpose sim` writes it, `fidpose eval` reads it): JSON
// lines, a header line then one line per frame.
//
//   {"fidpose_truth": 1, "scene": "scene.yaml", "scene_name": "...", "seed": 7, "frames": 60,
//    "width": 1280, "height": 960, "camera": "camera.yaml",
//    "targets": [{"name": "mockup", "map": "mockup.map.yaml"}]}
//   {"frame": 0, "image": "frame_000000.png", "utime": 0,
//    "targets": [{"name": "mockup", "q_wxyz": [...], "t": [...], "v": [...], "w": [...], "centre": [...],
//                 "pose_index": -1, "run": 0,
//                 "markers": [{"id": 3, "dictionary": "DICT_6X6_250", "visible": true, "side_px": 54.2,
//                              "corners": [[u, v], [u, v], [u, v], [u, v]]}]}]}
//
// Poses are T_C_T (quaternion w, x, y, z and translation in metres, camera frame); v, w and centre are the
// target's velocity (m/s), angular velocity (rad/s) and rotation centre (m) in C. Corners are the exact
// projections of the markers' black squares, pixels, OpenCV's convention, printed order TL TR BR BL.
// Paths in the header are relative to the truth file's folder.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry2d.hpp"
#include "geometry/pose.hpp"

namespace fidpose::tools {

struct TruthMarker {
  int id = 0;
  std::string dictionary;  ///< OpenCV's name, or "DOTS" (detect's names)
  bool visible = false;    ///< entirely inside the image and facing the camera
  double side_px = 0.0;
  std::array<Point2, 4> corners{};
};

struct TruthTarget {
  std::string name;
  Pose T_C_T = Pose::Identity();
  Eigen::Vector3d v_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_centre_C = Eigen::Vector3d::Zero();
  int pose_index = -1;
  int run = 0;
  std::vector<TruthMarker> markers;  ///< the markers drawn (facing the camera)
};

struct TruthFrame {
  int frame = 0;
  std::string image;  ///< file name, relative to the truth file's folder
  std::int64_t utime = 0;
  std::vector<TruthTarget> targets;
};

struct TruthTargetFiles {
  std::string name;
  std::string map;  ///< the target's marker map (what the pipeline is given)
};

struct TruthHeader {
  std::string scene;  ///< the scene file, as copied next to the truth
  std::string scene_name;
  std::uint64_t seed = 0;
  int frames = 0;
  int width = 0;
  int height = 0;
  std::string camera;  ///< the pipeline's calibration file
  std::vector<TruthTargetFiles> targets;
};

/// The header line (no newline).
std::string truthHeaderLine(const TruthHeader& header);
/// A frame's line (no newline).
std::string truthFrameLine(const TruthFrame& frame);

/// A whole truth file as read.
struct TruthFile {
  std::string folder;  ///< the folder the file is in (header paths are relative to it)
  TruthHeader header;
  std::vector<TruthFrame> frames;

  /// Reads and checks `path`. Throws ToolError naming the file, the line and what is wrong.
  static TruthFile load(const std::string& path);
  /// The frame whose image has the file name `name` (no folder), or null.
  [[nodiscard]] const TruthFrame* findImage(const std::string& name) const;
  /// The index of target `name` in the header, or -1.
  [[nodiscard]] int targetIndex(const std::string& name) const;
};

}  // namespace fidpose::tools
