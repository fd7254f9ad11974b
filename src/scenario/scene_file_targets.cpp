// SPDX-License-Identifier: Apache-2.0
// Scene files: the targets (their kinds and marker layouts) and their trajectories.
#include <algorithm>
#include <cmath>

#include "dots/dot_layout.hpp"
#include "scenario/scene_fields.hpp"
#include "scenario/scene_file.hpp"
#include "scenario/scene_targets.hpp"
#include "text/file_name.hpp"

namespace fidpose {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr int kMaxMarkerId = 100000;

bool readDictionary(Fields& f, DictionaryId* id) {
  std::string name;
  if (!f.text("dictionary", &name, true)) return false;
  if (name.empty()) return true;
  const Dictionary* d = findDictionary(name);
  if (d == nullptr) {
    return f.fail("dictionary", "unknown dictionary '" + name + "' (OpenCV's names, e.g. DICT_6X6_250)");
  }
  *id = d->id;
  return true;
}

bool readGrid(Fields& f, GridLayout* g) {
  f.allowKeys({"rows", "cols", "side_m", "gap_m", "margin_m", "dictionary", "dots", "first_id"});
  f.require("rows");
  f.integer("rows", 1, 64, &g->rows);
  f.require("cols");
  f.integer("cols", 1, 64, &g->cols);
  f.require("side_m");
  f.number("side_m", 1e-4, 100, &g->side_m);
  g->gap_m = 0.25 * g->side_m;
  f.number("gap_m", 0, 100, &g->gap_m);
  g->margin_m = 0.25 * g->side_m;
  f.number("margin_m", 0, 100, &g->margin_m);
  bool dots = false;
  f.boolean("dots", &dots);
  g->style = dots ? MarkerStyle::kDots : MarkerStyle::kCoded;
  if (f.ok() && dots && f.has("dictionary")) return f.fail("dictionary", "dot markers have no dictionary");
  readDictionary(f, &g->dictionary);
  g->first_id = dots ? 1 : 0;
  f.integer("first_id", 0, kMaxMarkerId, &g->first_id);
  return f.ok();
}

/// addGrid, its refusal reported at the section `at` (the grid, or the marker).
bool addGridAt(Fields& at, const GridLayout& g, const Pose& T_T_P, double half_w, double half_h,
               double reflectance, TargetSpec* t) {
  std::string why;
  if (!addGrid(g, T_T_P, half_w, half_h, reflectance, t, &why)) return at.fail("", why);
  return true;
}

bool readBox(Fields& f, ParseError* error, TargetSpec* t) {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  f.require("size_m");
  if (!readVector3(f, "size_m", &size, kMaxSceneSizeM)) return false;
  if (!(size.minCoeff() > 0.0)) return f.fail("size_m", "must be positive");
  double reflectance = 0.6;
  f.number("face_reflectance", 0, 1, &reflectance);
  f.require("faces");
  const YamlNode* faces =
      readSequence(f, "faces", true, "must be a list of faces, each {face: +x, grid: {...}}");
  if (faces == nullptr) return false;
  bool used[6] = {false, false, false, false, false, false};
  for (std::size_t i = 0; i < faces->items.size(); ++i) {
    Fields item = itemSection(*faces, f.pathOf("faces"), i, error);
    item.allowKeys({"face", "grid"});
    std::string name;
    item.require("face");
    if (!item.text("face", &name, true)) return false;
    BoxFace face;
    if (!boxFaceFromName(name, &face))
      return item.fail("face", "must be one of +x, -x, +y, -y, +z, -z (got '" + name + "')");
    if (used[static_cast<int>(face)]) return item.fail("face", "face " + name + " given twice");
    used[static_cast<int>(face)] = true;
    GridLayout g;
    Fields grid = requiredSection(item, "grid", error);
    if (!readGrid(grid, &g)) return false;
    double half_w = 0, half_h = 0;
    const Pose T_T_F = boxFaceFrame(face, size, &half_w, &half_h);
    if (!addGridAt(grid, g, T_T_F, half_w, half_h, reflectance, t)) return false;
  }
  // The faces without markers are drawn too, so that the box hides what is behind it.
  for (int k = 0; k < 6; ++k) {
    if (used[k]) continue;
    double half_w = 0, half_h = 0;
    Plate plate;
    plate.T_T_P = boxFaceFrame(static_cast<BoxFace>(k), size, &half_w, &half_h);
    plate.reflectance = reflectance;
    plate.vertices_m = {{-half_w, half_h}, {half_w, half_h}, {half_w, -half_h}, {-half_w, -half_h}};
    t->plates.push_back(plate);
  }
  return true;
}

bool readStewartTop(Fields& f, TargetSpec* t) {
  double plate_radius = 0.3, marker_radius = 0.15, side = 0.1, reflectance = 0.85;
  f.number("plate_radius_m", 1e-3, 100, &plate_radius);
  f.number("marker_radius_m", 0, 100, &marker_radius);
  f.number("side_m", 1e-4, 100, &side);
  f.number("plate_reflectance", 0, 1, &reflectance);
  DictionaryId dict = DictionaryId::DICT_ARUCO_ORIGINAL;
  readDictionary(f, &dict);
  int ids[3] = {0, 1, 2};
  double v[3];
  int n = 0;
  if (!f.numbers("ids", v, 3, 3, &n)) return false;
  for (int k = 0; k < n; ++k) {
    if (!(v[k] >= 0 && v[k] <= kMaxMarkerId && v[k] == std::floor(v[k]))) {
      return f.fail("ids", "must be three whole numbers in 0.." + std::to_string(kMaxMarkerId));
    }
    ids[k] = static_cast<int>(v[k]);
  }
  std::string why;
  if (!makeStewartTop(plate_radius, marker_radius, side, dict, ids, reflectance, t, &why))
    return f.fail("", why);
  return true;
}

bool readPlates(Fields& f, ParseError* error, TargetSpec* t) {
  const YamlNode* plates = readSequence(f, "plates", false, "must be a list of plates");
  if (plates == nullptr) return f.ok();
  for (std::size_t i = 0; i < plates->items.size(); ++i) {
    Fields pl = itemSection(*plates, f.pathOf("plates"), i, error);
    pl.allowKeys({"pose", "size_m", "reflectance"});
    Plate plate;
    pl.number("reflectance", 0, 1, &plate.reflectance);
    double wh[2];
    pl.require("size_m");
    if (!pl.numbers("size_m", wh, 2, 2)) return false;
    if (!(wh[0] > 0 && wh[1] > 0 && wh[0] <= kMaxSceneSizeM && wh[1] <= kMaxSceneSizeM))
      return pl.fail("size_m", "must be positive and at most 100 m");
    if (!readPose(pl.section("pose"), &plate.T_T_P)) return false;
    const double hw = 0.5 * wh[0], hh = 0.5 * wh[1];
    plate.vertices_m = {{-hw, hh}, {hw, hh}, {hw, -hh}, {-hw, -hh}};
    t->plates.push_back(plate);
  }
  return true;
}

bool readMarkerList(Fields& f, ParseError* error, TargetSpec* t) {
  f.require("list");
  const YamlNode* list = readSequence(f, "list", true, "must be a list of markers");
  if (list == nullptr) return false;
  if (list->items.size() > static_cast<std::size_t>(kMaxTargetMarkers)) {
    return f.fail("list", "more than " + std::to_string(kMaxTargetMarkers) + " markers on one target",
                  StatusCode::kCapacityExceeded);
  }
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    Fields m = itemSection(*list, f.pathOf("list"), i, error);
    m.allowKeys({"id", "dictionary", "dots", "side_m", "t_m", "rpy_deg", "q_wxyz"});
    GridLayout g;
    int dots = 0;
    m.integer("dots", 1, kMaxDots, &dots);
    g.style = dots > 0 ? MarkerStyle::kDots : MarkerStyle::kCoded;
    g.first_id = dots;
    if (dots == 0) {
      m.require("id");
      m.integer("id", 0, kMaxMarkerId, &g.first_id);
      readDictionary(m, &g.dictionary);
    }
    m.require("side_m");
    m.number("side_m", 1e-4, 100, &g.side_m);
    Pose T_T_M = Pose::Identity();
    if (!readPoseKeys(m, &T_T_M)) return false;
    g.margin_m = 0.0;
    // One marker, as a 1 x 1 grid on its own plate the size of the marker plus a cell's margin.
    TargetSpec one;
    if (!addGridAt(m, g, T_T_M, 0, 0, 1.0, &one)) return false;
    const MapMarker& mm = one.markers.front();
    for (const MapMarker& other : t->markers) {
      if (other.kind == mm.kind && other.id == mm.id &&
          (mm.kind == MarkerKind::kDots || other.dictionary == mm.dictionary))
        return m.fail("", "marker appears twice on the target");
    }
    t->markers.push_back(mm);
    t->T_T_M_actual.push_back(one.T_T_M_actual.front());
  }
  return readPlates(f, error, t);
}

bool readPoseList(Fields& f, std::string_view key, ParseError* error, std::vector<Pose>* poses) {
  f.require(key);
  const YamlNode* list = readSequence(f, key, true, "must be a list of poses");
  if (list == nullptr) return false;
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    Pose T = Pose::Identity();
    if (!readPose(itemSection(*list, f.pathOf(key), i, error), &T)) return false;
    poses->push_back(T);
  }
  return true;
}

bool statusOk(Fields& f, const Status& s) {
  if (s.ok()) return true;
  return f.fail("", s.detail != nullptr ? s.detail : "invalid trajectory");
}

/// The trajectory keys every kind takes, and each kind's own.
bool allowTrajectoryKeys(Fields& f, const std::string& kind) {
  std::vector<std::string_view> allowed = {"kind", "runs", "run_gap_s"};
  if (kind == "static") allowed.insert(allowed.end(), {"pose", "frames"});
  if (kind == "poses") allowed.insert(allowed.end(), {"poses", "frames_per_pose"});
  if (kind == "stewart_table") allowed.insert(allowed.end(), {"base", "frames_per_pose"});
  if (kind == "iso9283") {
    allowed.insert(allowed.end(),
                   {"centre_m", "size_m", "box_rpy_deg", "orientation_rpy_deg", "frames_per_pose"});
  }
  if (kind == "rotation_slide") {
    allowed.insert(allowed.end(), {"start", "axis", "pivot_m", "rate_deg_s", "slide", "speed_m_s", "frames"});
  }
  return allowKeysFor(f, allowed, "a trajectory of kind " + kind);
}

bool readIso9283Poses(Fields& f, std::vector<Pose>* poses) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), size = Eigen::Vector3d::Zero(),
                  box_rpy = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  f.require("centre_m");
  readVector3(f, "centre_m", &centre);
  f.require("size_m");
  readVector3(f, "size_m", &size, kMaxSceneSizeM);
  readVector3(f, "box_rpy_deg", &box_rpy);
  readVector3(f, "orientation_rpy_deg", &rpy);
  if (!f.ok()) return false;
  if (!(size.minCoeff() > 0.0)) return f.fail("size_m", "must be positive");
  auto rot = [](const Eigen::Vector3d& a) -> Eigen::Matrix3d {
    const Pose T = poseFromXyzMmAlphaBetaGammaDeg(0, 0, 0, a.x(), a.y(), a.z());
    return T.linear();
  };
  *poses = iso9283Poses(centre, size, rot(box_rpy), rot(rpy));
  return true;
}

bool readRotationSlide(Fields& f, double rate_hz, int frames, ParseError* error,
                       std::vector<TrajectorySample>* once) {
  RotationSlideParams p;
  p.frame_rate_hz = rate_hz;
  p.frames = frames;
  double rate_deg = 0.0;
  if (!readPose(requiredSection(f, "start", error), &p.T_B_T0)) return false;
  readVector3(f, "axis", &p.axis_B);
  readVector3(f, "pivot_m", &p.pivot_B);
  f.number("rate_deg_s", -36000, 36000, &rate_deg);
  readVector3(f, "slide", &p.slide_B);
  f.number("speed_m_s", -1000, 1000, &p.speed_m_s);
  if (!f.ok()) return false;
  p.rate_rad_s = rate_deg * kDegToRad;
  return statusOk(f, rotationWithSlide(p, once));
}

/// Whether `per_run` samples repeated `runs` times fit the frame limit, checked before any sample is made.
bool fitsFrames(Fields& f, std::int64_t per_run, int runs) {
  if (per_run * runs <= kMaxSceneFrames) return true;
  return f.fail("",
                std::to_string(per_run * runs) + " frames, more than the scene's limit of " +
                    std::to_string(kMaxSceneFrames),
                StatusCode::kCapacityExceeded);
}

/// The trajectory of `t`.
bool readTrajectory(Fields f, double rate_hz, ParseError* error, TargetSpec* t) {
  std::string kind;
  f.require("kind");
  if (!f.text("kind", &kind, true)) return false;
  if (kind != "static" && kind != "poses" && kind != "stewart_table" && kind != "iso9283" &&
      kind != "rotation_slide") {
    return f.fail("kind",
                  "must be static, poses, rotation_slide, stewart_table or iso9283 (got '" + kind + "')");
  }
  if (!allowTrajectoryKeys(f, kind)) return false;
  int runs = 1;
  double gap = 0.0;
  f.integer("runs", 1, 10000, &runs);
  f.number("run_gap_s", 0, 1e6, &gap);
  std::vector<TrajectorySample> once;
  int frames_per_pose = 1;
  f.integer("frames_per_pose", 1, kMaxSceneFrames, &frames_per_pose);
  int frames = 1;
  if (kind == "rotation_slide") f.require("frames");
  f.integer("frames", 1, kMaxSceneFrames, &frames);
  if (!f.ok()) return false;
  if (kind == "static") {
    Pose T = Pose::Identity();
    if (!readPose(requiredSection(f, "pose", error), &T) || !fitsFrames(f, frames, runs)) return false;
    if (!statusOk(f, poseTableTrajectory({T}, frames, rate_hz, &once))) return false;
    for (TrajectorySample& s : once) s.pose_index = -1;
  } else if (kind == "rotation_slide") {
    if (!fitsFrames(f, frames, runs) || !readRotationSlide(f, rate_hz, frames, error, &once)) return false;
  } else {
    std::vector<Pose> poses;
    if (kind == "poses") {
      if (!readPoseList(f, "poses", error, &poses)) return false;
    } else if (kind == "stewart_table") {
      Pose T_B_base = Pose::Identity();
      if (!readPose(f.section("base"), &T_B_base)) return false;
      for (const Pose& T_base_P : stewartPaperPoses()) poses.push_back(T_B_base * T_base_P);
    } else if (!readIso9283Poses(f, &poses)) {
      return false;
    }
    if (!fitsFrames(f, static_cast<std::int64_t>(poses.size()) * frames_per_pose, runs)) return false;
    if (!statusOk(f, poseTableTrajectory(poses, frames_per_pose, rate_hz, &once))) return false;
  }
  if (!f.ok()) return false;
  return statusOk(f, repeatRuns(once, runs, gap, rate_hz, &t->trajectory));
}

/// The keys every target takes, and each kind's own.
bool allowTargetKeys(Fields& f, const std::string& kind) {
  std::vector<std::string_view> allowed = {"name", "kind", "marker_reflectance", "placement_error",
                                           "trajectory"};
  if (kind == "board") allowed.insert(allowed.end(), {"grid", "plate_reflectance"});
  if (kind == "box") allowed.insert(allowed.end(), {"size_m", "face_reflectance", "faces"});
  if (kind == "stewart_top") {
    allowed.insert(allowed.end(),
                   {"plate_radius_m", "marker_radius_m", "side_m", "dictionary", "ids", "plate_reflectance"});
  }
  if (kind == "markers") allowed.insert(allowed.end(), {"list", "plates"});
  return allowKeysFor(f, allowed, "a target of kind " + kind);
}

/// What a target of `kind` holds: its markers and plates.
bool readTargetKind(Fields& f, const std::string& kind, ParseError* error, TargetSpec* t) {
  if (kind == "board") {
    t->kind = TargetKind::kBoard;
    GridLayout g;
    double reflectance = 0.92;
    f.number("plate_reflectance", 0, 1, &reflectance);
    Fields grid = requiredSection(f, "grid", error);
    return readGrid(grid, &g) && addGridAt(grid, g, Pose::Identity(), 0, 0, reflectance, t);
  }
  if (kind == "box") {
    t->kind = TargetKind::kBox;
    return readBox(f, error, t);
  }
  if (kind == "stewart_top") {
    t->kind = TargetKind::kStewartTop;
    return readStewartTop(f, t);
  }
  t->kind = TargetKind::kMarkers;
  t->marker_quiet_zone_cells = 1.0;
  return readMarkerList(f, error, t);
}

/// The errors of a target the pipeline is not told about: its markers' reflectances and placement.
bool readTargetErrors(Fields& f, TargetSpec* t) {
  Fields m = f.section("marker_reflectance");
  m.allowKeys({"black", "white"});
  m.number("black", 0, 1, &t->marker_black);
  m.number("white", 0, 1, &t->marker_white);
  if (m.ok() && m.present() && !(t->marker_white > t->marker_black))
    return m.fail("", "white must be above black");
  Fields e = f.section("placement_error");
  double sigma_deg = 0.0;
  e.allowKeys({"sigma_m", "sigma_deg"});
  e.number("sigma_m", 0, 1, &t->placement_sigma_m);
  e.number("sigma_deg", 0, 90, &sigma_deg);
  t->placement_sigma_rad = sigma_deg * kDegToRad;
  return f.ok();
}

}  // namespace

bool readTargets(Fields& root, ParseError* error, SceneSpec* spec) {
  root.require("targets");
  const YamlNode* targets = readSequence(root, "targets", true, "must be a list of at least one target");
  if (targets == nullptr) return false;
  if (targets->items.size() > static_cast<std::size_t>(kMaxSceneTargets)) {
    return root.fail("targets",
                     "more than " + std::to_string(kMaxSceneTargets) + " targets (the scene's limit)",
                     StatusCode::kCapacityExceeded);
  }
  std::size_t markers = 0;
  for (std::size_t i = 0; i < targets->items.size(); ++i) {
    Fields f = itemSection(*targets, "targets", i, error);
    TargetSpec t;
    std::string kind;
    f.require("name");
    f.text("name", &t.name, true);
    f.require("kind");
    f.text("kind", &kind, true);
    if (!f.ok()) return false;
    if (const char* why = fileNameProblem(t.name); why != nullptr) {
      return f.fail("name",
                    std::string("must be usable as a file name (its map is written as <name>.map.yaml), "
                                "but it ") +
                        why);
    }
    for (const TargetSpec& other : spec->targets) {
      if (other.name == t.name) return f.fail("name", "target '" + t.name + "' named twice");
    }
    if (kind != "board" && kind != "box" && kind != "stewart_top" && kind != "markers") {
      return f.fail("kind", "must be board, box, stewart_top or markers (got '" + kind + "')");
    }
    if (!allowTargetKeys(f, kind) || !readTargetKind(f, kind, error, &t) || !readTargetErrors(f, &t)) {
      return false;
    }
    if (t.markers.size() > static_cast<std::size_t>(kMaxTargetMarkers)) {
      return f.fail("",
                    std::to_string(t.markers.size()) + " markers, more than " +
                        std::to_string(kMaxTargetMarkers) + " on one target (a marker map's capacity)",
                    StatusCode::kCapacityExceeded);
    }
    markers += t.markers.size();
    if (markers > static_cast<std::size_t>(kMaxSceneMarkers)) {
      return f.fail("",
                    "the targets up to this one hold " + std::to_string(markers) + " markers, more than " +
                        std::to_string(kMaxSceneMarkers) + " in one scene",
                    StatusCode::kCapacityExceeded);
    }
    if (!readTrajectory(requiredSection(f, "trajectory", error), spec->camera.frame_rate_hz, error, &t)) {
      return false;
    }
    spec->frames = std::max(spec->frames, static_cast<int>(t.trajectory.size()));
    spec->targets.push_back(std::move(t));
  }
  const std::int64_t truth = std::int64_t{spec->frames} * static_cast<std::int64_t>(markers);
  if (root.ok() && truth > kMaxSceneTruthEntries) {
    return root.fail("targets",
                     std::to_string(spec->frames) + " frames of " + std::to_string(markers) +
                         " markers are " + std::to_string(truth) + " marker truth entries, more than " +
                         std::to_string(kMaxSceneTruthEntries) + " (the scene's limit)",
                     StatusCode::kCapacityExceeded);
  }
  return root.ok();
}

}  // namespace fidpose
