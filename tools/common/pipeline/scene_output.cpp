// SPDX-License-Identifier: Apache-2.0
#include "tools/common/pipeline/scene_output.hpp"

#include <algorithm>
#include <cstdio>

#include "map/map_yaml.hpp"
#include "platform/files/text_file.hpp"
#include "scenario/scene_file.hpp"
#include "text/utf8.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

SceneSpec loadScene(const std::string& path, std::string* text_out) {
  std::string text, why;
  constexpr std::size_t kMaxSceneBytes = 16u << 20;
  if (!platform::readTextFile(path, &text, &why, kMaxSceneBytes)) throw ToolError(why);
  SceneSpec spec;
  const ParseError e = parseSceneFile(text, &spec);
  if (!e.ok()) throw ToolError(path + ": " + e.toString());
  if (text_out != nullptr) *text_out = std::move(text);
  return spec;
}

std::string cameraFileText(const PinholeRadtan& c) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "%%YAML:1.0\n---\n# fidpose sim: the calibration the pipeline is given\n"
                "image_width: %d\nimage_height: %d\n"
                "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                "   data: [ %.17g, 0., %.17g, 0., %.17g, %.17g, 0., 0., 1. ]\n"
                "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 8\n   dt: d\n"
                "   data: [ %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g ]\n",
                c.width, c.height, c.fx, c.cx, c.fy, c.cy, c.dist[0], c.dist[1], c.dist[2], c.dist[3],
                c.dist[4], c.dist[5], c.dist[6], c.dist[7]);
  return buf;
}

std::string targetMapText(const TargetSpec& target) {
  MarkerMap map;
  if (!map.init(std::max<std::size_t>(1, target.markers.size())).ok())
    throw ToolError("map: cannot allocate");
  const std::string name(utf8Prefix(target.name, MarkerMap::kMaxNameLength));
  if (!map.setName(name).ok()) throw ToolError("target '" + target.name + "': name not usable as a map name");
  map.setFrame("T of target '" + std::string(utf8Prefix(name, 40)) + "' in the scene file");
  for (const MapMarker& m : target.markers) {
    const Status s = map.add(m);
    if (!s.ok())
      throw ToolError("target '" + target.name + "': " + (s.detail != nullptr ? s.detail : "bad marker"));
  }
  return formatMarkerMap(map);
}

TruthFrame truthFrame(const SceneSpec& spec, const FrameTruth& truth, const MarkerTruth* markers,
                      int marker_count, const std::string& image) {
  TruthFrame f;
  f.frame = truth.frame;
  f.image = image;
  f.utime = truth.utime;
  for (const TargetTruth& t : truth.targets) {
    TruthTarget out;
    out.name = spec.targets[static_cast<std::size_t>(t.target)].name;
    out.T_C_T = t.T_C_T;
    out.v_C = t.v_C;
    out.w_C = t.w_C;
    out.rotation_centre_C = t.rotation_centre_C;
    out.pose_index = t.pose_index;
    out.run = t.run;
    f.targets.push_back(std::move(out));
  }
  for (int i = 0; i < marker_count && i < static_cast<int>(truth.owners.size()); ++i) {
    const MarkerTruth& m = markers[i];
    TruthMarker tm;
    tm.id = m.id;
    tm.dictionary = m.style == MarkerStyle::kDots ? "DOTS" : dictionary(m.dictionary).name;
    tm.visible = m.visible;
    tm.side_px = m.side_px;
    for (int k = 0; k < 4; ++k) tm.corners[static_cast<std::size_t>(k)] = m.corners[k];
    f.targets[static_cast<std::size_t>(truth.owners[static_cast<std::size_t>(i)].target)].markers.push_back(
        tm);
  }
  return f;
}

std::string frameFileName(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06d.png", frame);
  return buf;
}

}  // namespace fidpose::tools
