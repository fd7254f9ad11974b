// SPDX-License-Identifier: Apache-2.0
// Scene files: the targets (their kinds and marker layouts) and their trajectories.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "dots/dot_layout.hpp"
#include "scenario/scene_reader.hpp"
#include "scenario/scene_targets.hpp"

namespace fidpose::scenario {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

bool readDictionary(SceneReader& r, const YamlNode& map, const std::string& path, DictionaryId* id) {
  std::string name;
  if (!r.text(map, path, "dictionary", &name, false)) return false;
  if (name.empty()) return true;
  const Dictionary* d = findDictionary(name);
  if (d == nullptr) {
    return r.fail(*map.find("dictionary"), joinPath(path, "dictionary"),
                  "unknown dictionary '" + name + "' (OpenCV's names, e.g. DICT_6X6_250)");
  }
  *id = d->id;
  return true;
}

bool readGrid(SceneReader& r, const YamlNode& node, const std::string& path, GridLayout* g) {
  if (!r.mapping(node, path,
                 {"rows", "cols", "side_m", "gap_m", "margin_m", "dictionary", "dots", "first_id"})) {
    return false;
  }
  r.integer(node, path, "rows", &g->rows, true, 1, 64);
  r.integer(node, path, "cols", &g->cols, true, 1, 64);
  r.number(node, path, "side_m", &g->side_m, true, 1e-4, 100);
  g->gap_m = 0.25 * g->side_m;
  r.number(node, path, "gap_m", &g->gap_m, false, 0, 100);
  g->margin_m = 0.25 * g->side_m;
  r.number(node, path, "margin_m", &g->margin_m, false, 0, 100);
  bool dots = false;
  r.boolean(node, path, "dots", &dots, false);
  g->style = dots ? sim::MarkerStyle::kDots : sim::MarkerStyle::kCoded;
  if (dots && node.find("dictionary") != nullptr) {
    return r.fail(*node.find("dictionary"), joinPath(path, "dictionary"), "dot markers have no dictionary");
  }
  readDictionary(r, node, path, &g->dictionary);
  g->first_id = dots ? 1 : 0;
  r.integer(node, path, "first_id", &g->first_id, false, 0, 100000);
  return !r.failed();
}

bool addGridAt(SceneReader& r, const YamlNode& at, const std::string& path, const GridLayout& g,
               const Pose& T_T_P, double half_w, double half_h, double reflectance, TargetSpec* t) {
  std::string why;
  if (!addGrid(g, T_T_P, half_w, half_h, reflectance, t, &why)) return r.fail(at, path, why);
  return true;
}

bool readBox(SceneReader& r, const YamlNode& node, const std::string& path, TargetSpec* t) {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  if (!r.vector3(node, path, "size_m", &size, true)) return false;
  if (!(size.minCoeff() > 0.0))
    return r.fail(*node.find("size_m"), joinPath(path, "size_m"), "must be positive");
  double reflectance = 0.6;
  r.number(node, path, "face_reflectance", &reflectance, false, 0, 1);
  const YamlNode* faces = r.entry(node, path, "faces", true);
  if (faces == nullptr) return false;
  const std::string fp = joinPath(path, "faces");
  if (faces->kind != YamlNode::Kind::kSequence || faces->items.empty())
    return r.fail(*faces, fp, "must be a list of faces, each {face: +x, grid: {...}}");
  bool used[6] = {false, false, false, false, false, false};
  for (std::size_t i = 0; i < faces->items.size(); ++i) {
    const YamlNode& f = faces->items[i];
    const std::string p = indexPath(fp, i);
    if (!r.mapping(f, p, {"face", "grid"})) return false;
    std::string name;
    if (!r.text(f, p, "face", &name, true)) return false;
    BoxFace face;
    if (!boxFaceFromName(name, &face))
      return r.fail(*f.find("face"), joinPath(p, "face"),
                    "must be one of +x, -x, +y, -y, +z, -z (got '" + name + "')");
    if (used[static_cast<int>(face)])
      return r.fail(*f.find("face"), joinPath(p, "face"), "face " + name + " given twice");
    used[static_cast<int>(face)] = true;
    GridLayout g;
    const YamlNode* grid = r.entry(f, p, "grid", true);
    if (grid == nullptr || !readGrid(r, *grid, joinPath(p, "grid"), &g)) return false;
    double half_w = 0, half_h = 0;
    const Pose T_T_F = boxFaceFrame(face, size, &half_w, &half_h);
    if (!addGridAt(r, *grid, joinPath(p, "grid"), g, T_T_F, half_w, half_h, reflectance, t)) return false;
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

bool readStewartTop(SceneReader& r, const YamlNode& node, const std::string& path, TargetSpec* t) {
  double plate_radius = 0.3, marker_radius = 0.15, side = 0.1, reflectance = 0.85;
  r.number(node, path, "plate_radius_m", &plate_radius, false, 1e-3, 100);
  r.number(node, path, "marker_radius_m", &marker_radius, false, 0, 100);
  r.number(node, path, "side_m", &side, false, 1e-4, 100);
  r.number(node, path, "plate_reflectance", &reflectance, false, 0, 1);
  DictionaryId dict = DictionaryId::DICT_ARUCO_ORIGINAL;
  readDictionary(r, node, path, &dict);
  int ids[3] = {0, 1, 2};
  if (const YamlNode* n = r.entry(node, path, "ids", false)) {
    double v[3];
    if (!r.numbers(*n, joinPath(path, "ids"), v, 3)) return false;
    for (int k = 0; k < 3; ++k) ids[k] = static_cast<int>(v[k]);
  }
  if (r.failed()) return false;
  std::string why;
  if (!makeStewartTop(plate_radius, marker_radius, side, dict, ids, reflectance, t, &why))
    return r.fail(node, path, why);
  return true;
}

bool readMarkerList(SceneReader& r, const YamlNode& node, const std::string& path, TargetSpec* t) {
  const YamlNode* list = r.entry(node, path, "list", true);
  if (list == nullptr) return false;
  const std::string lp = joinPath(path, "list");
  if (list->kind != YamlNode::Kind::kSequence || list->items.empty())
    return r.fail(*list, lp, "must be a list of markers");
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const YamlNode& m = list->items[i];
    const std::string p = indexPath(lp, i);
    if (!r.mapping(m, p, {"id", "dictionary", "dots", "side_m", "t_m", "rpy_deg", "q_wxyz"})) return false;
    GridLayout g;
    int dots = 0;
    r.integer(m, p, "dots", &dots, false, 1, kMaxDots);
    g.style = dots > 0 ? sim::MarkerStyle::kDots : sim::MarkerStyle::kCoded;
    g.first_id = dots;
    if (dots == 0) {
      r.integer(m, p, "id", &g.first_id, true, 0, 100000);
      readDictionary(r, m, p, &g.dictionary);
    }
    r.number(m, p, "side_m", &g.side_m, true, 1e-4, 100);
    YamlNode pose_node = m;
    pose_node.entries.clear();
    for (const auto& e : m.entries) {
      if (e.key == "t_m" || e.key == "rpy_deg" || e.key == "q_wxyz") pose_node.entries.push_back(e);
    }
    Pose T_T_M = Pose::Identity();
    if (!r.pose(pose_node, p, &T_T_M)) return false;
    g.margin_m = 0.0;
    // One marker, as a 1 x 1 grid on its own plate the size of the marker plus a cell's margin.
    TargetSpec one;
    if (!addGridAt(r, m, p, g, T_T_M, 0, 0, 1.0, &one)) return false;
    for (const MapMarker& other : t->markers) {
      const MapMarker& mm = one.markers.front();
      if (other.kind == mm.kind && other.id == mm.id &&
          (mm.kind == MarkerKind::kDots || other.dictionary == mm.dictionary))
        return r.fail(m, p, "marker appears twice on the target");
    }
    t->markers.push_back(one.markers.front());
    t->T_T_M_actual.push_back(one.T_T_M_actual.front());
  }
  if (const YamlNode* plates = r.entry(node, path, "plates", false)) {
    const std::string pp = joinPath(path, "plates");
    if (plates->kind != YamlNode::Kind::kSequence) return r.fail(*plates, pp, "must be a list of plates");
    for (std::size_t i = 0; i < plates->items.size(); ++i) {
      const YamlNode& pl = plates->items[i];
      const std::string p = indexPath(pp, i);
      if (!r.mapping(pl, p, {"pose", "size_m", "reflectance"})) return false;
      Plate plate;
      r.number(pl, p, "reflectance", &plate.reflectance, false, 0, 1);
      const YamlNode* size = r.entry(pl, p, "size_m", true);
      double wh[2];
      if (size == nullptr || !r.numbers(*size, joinPath(p, "size_m"), wh, 2)) return false;
      if (!(wh[0] > 0 && wh[1] > 0)) return r.fail(*size, joinPath(p, "size_m"), "must be positive");
      if (const YamlNode* pose = r.entry(pl, p, "pose", false)) {
        if (!r.pose(*pose, joinPath(p, "pose"), &plate.T_T_P)) return false;
      }
      const double hw = 0.5 * wh[0], hh = 0.5 * wh[1];
      plate.vertices_m = {{-hw, hh}, {hw, hh}, {hw, -hh}, {-hw, -hh}};
      t->plates.push_back(plate);
    }
  }
  return !r.failed();
}

bool readPoseList(SceneReader& r, const YamlNode& node, const std::string& path, std::vector<Pose>* poses) {
  if (node.kind != YamlNode::Kind::kSequence || node.items.empty())
    return r.fail(node, path, "must be a list of poses");
  for (std::size_t i = 0; i < node.items.size(); ++i) {
    Pose T = Pose::Identity();
    if (!r.pose(node.items[i], indexPath(path, i), &T)) return false;
    poses->push_back(T);
  }
  return true;
}

bool statusOk(SceneReader& r, const YamlNode& node, const std::string& path, const Status& s) {
  if (s.ok()) return true;
  return r.fail(node, path, s.detail != nullptr ? s.detail : "invalid trajectory");
}

bool readTrajectory(SceneReader& r, const YamlNode& node, const std::string& path, double rate_hz,
                    TargetSpec* t) {
  if (node.kind != YamlNode::Kind::kMapping) return r.fail(node, path, "must be a mapping");
  std::string kind;
  if (!r.text(node, path, "kind", &kind, true)) return false;
  if (kind != "static" && kind != "poses" && kind != "stewart_table" && kind != "iso9283" &&
      kind != "rotation_slide") {
    return r.fail(*node.find("kind"), joinPath(path, "kind"),
                  "must be static, poses, rotation_slide, stewart_table or iso9283 (got '" + kind + "')");
  }
  std::vector<const char*> allowed = {"kind", "runs", "run_gap_s"};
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
  for (const YamlEntry& entry : node.entries) {
    const std::string& key = entry.key;
    const YamlNode& value = entry.value;
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
        allowed.end())
      return r.fail(value, joinPath(path, key.c_str()), "unknown key for a trajectory of kind " + kind);
  }
  std::vector<sim::TrajectorySample> once;
  int frames_per_pose = 1;
  r.integer(node, path, "frames_per_pose", &frames_per_pose, false, 1, kMaxSceneFrames);
  if (kind == "static") {
    Pose T = Pose::Identity();
    int frames = 1;
    r.integer(node, path, "frames", &frames, false, 1, kMaxSceneFrames);
    const YamlNode* p = r.entry(node, path, "pose", true);
    if (p == nullptr || !r.pose(*p, joinPath(path, "pose"), &T)) return false;
    if (!statusOk(r, node, path, sim::poseTableTrajectory({T}, frames, rate_hz, &once))) return false;
    for (sim::TrajectorySample& s : once) s.pose_index = -1;
  } else if (kind == "poses" || kind == "stewart_table" || kind == "iso9283") {
    std::vector<Pose> poses;
    if (kind == "poses") {
      const YamlNode* list = r.entry(node, path, "poses", true);
      if (list == nullptr || !readPoseList(r, *list, joinPath(path, "poses"), &poses)) return false;
    } else if (kind == "stewart_table") {
      Pose T_B_base = Pose::Identity();
      if (const YamlNode* b = r.entry(node, path, "base", false)) {
        if (!r.pose(*b, joinPath(path, "base"), &T_B_base)) return false;
      }
      for (const Pose& T_base_P : sim::stewartPaperPoses()) poses.push_back(T_B_base * T_base_P);
    } else {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero(), size = Eigen::Vector3d::Zero(),
                      box_rpy = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
      r.vector3(node, path, "centre_m", &centre, true);
      r.vector3(node, path, "size_m", &size, true);
      r.vector3(node, path, "box_rpy_deg", &box_rpy, false);
      r.vector3(node, path, "orientation_rpy_deg", &rpy, false);
      if (r.failed()) return false;
      if (!(size.minCoeff() > 0.0))
        return r.fail(*node.find("size_m"), joinPath(path, "size_m"), "must be positive");
      auto rot = [](const Eigen::Vector3d& a) -> Eigen::Matrix3d {
        const Pose T = sim::poseFromXyzMmAlphaBetaGammaDeg(0, 0, 0, a.x(), a.y(), a.z());
        return T.linear();
      };
      poses = sim::iso9283Poses(centre, size, rot(box_rpy), rot(rpy));
    }
    if (!statusOk(r, node, path, sim::poseTableTrajectory(poses, frames_per_pose, rate_hz, &once)))
      return false;
  } else if (kind == "rotation_slide") {
    sim::RotationSlideParams p;
    p.frame_rate_hz = rate_hz;
    double rate_deg = 0.0;
    const YamlNode* start = r.entry(node, path, "start", true);
    if (start == nullptr || !r.pose(*start, joinPath(path, "start"), &p.T_B_T0)) return false;
    r.vector3(node, path, "axis", &p.axis_B, false);
    r.vector3(node, path, "pivot_m", &p.pivot_B, false);
    r.number(node, path, "rate_deg_s", &rate_deg, false, -36000, 36000);
    r.vector3(node, path, "slide", &p.slide_B, false);
    r.number(node, path, "speed_m_s", &p.speed_m_s, false, -1000, 1000);
    r.integer(node, path, "frames", &p.frames, true, 1, kMaxSceneFrames);
    if (r.failed()) return false;
    p.rate_rad_s = rate_deg * kDegToRad;
    if (!statusOk(r, node, path, sim::rotationWithSlide(p, &once))) return false;
  } else {
    return r.fail(*node.find("kind"), joinPath(path, "kind"),
                  "must be static, poses, rotation_slide, stewart_table or iso9283 (got '" + kind + "')");
  }
  int runs = 1;
  double gap = 0.0;
  r.integer(node, path, "runs", &runs, false, 1, 10000);
  r.number(node, path, "run_gap_s", &gap, false, 0, 1e6);
  if (r.failed()) return false;
  if (static_cast<long long>(once.size()) * runs > kMaxSceneFrames)
    return r.fail(node, path, "more than " + std::to_string(kMaxSceneFrames) + " frames");
  return statusOk(r, node, path, sim::repeatRuns(once, runs, gap, rate_hz, &t->trajectory));
}

}  // namespace

bool readTargets(SceneReader& r, const YamlNode& targets, SceneSpec* spec) {
  const std::string path = "targets";
  if (targets.kind != YamlNode::Kind::kSequence || targets.items.empty())
    return r.fail(targets, path, "must be a list of at least one target");
  for (std::size_t i = 0; i < targets.items.size(); ++i) {
    const YamlNode& node = targets.items[i];
    const std::string p = indexPath(path, i);
    if (node.kind != YamlNode::Kind::kMapping) return r.fail(node, p, "must be a mapping");
    TargetSpec t;
    std::string kind;
    r.text(node, p, "name", &t.name, true);
    r.text(node, p, "kind", &kind, true);
    if (r.failed()) return false;
    for (const TargetSpec& other : spec->targets) {
      if (other.name == t.name)
        return r.fail(*node.find("name"), joinPath(p, "name"), "target '" + t.name + "' named twice");
    }
    if (kind != "board" && kind != "box" && kind != "stewart_top" && kind != "markers") {
      return r.fail(*node.find("kind"), joinPath(p, "kind"),
                    "must be board, box, stewart_top or markers (got '" + kind + "')");
    }
    const char* const kCommon[] = {"name", "kind", "marker_reflectance", "placement_error", "trajectory"};
    std::vector<const char*> allowed(std::begin(kCommon), std::end(kCommon));
    if (kind == "board") allowed.insert(allowed.end(), {"grid", "plate_reflectance"});
    if (kind == "box") allowed.insert(allowed.end(), {"size_m", "face_reflectance", "faces"});
    if (kind == "stewart_top") {
      allowed.insert(allowed.end(), {"plate_radius_m", "marker_radius_m", "side_m", "dictionary", "ids",
                                     "plate_reflectance"});
    }
    if (kind == "markers") allowed.insert(allowed.end(), {"list", "plates"});
    for (const YamlEntry& entry : node.entries) {
      const std::string& key = entry.key;
      const YamlNode& value = entry.value;
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
          allowed.end())
        return r.fail(value, joinPath(p, key.c_str()), "unknown key for a target of kind " + kind);
    }
    if (kind == "board") {
      t.kind = TargetKind::kBoard;
      GridLayout g;
      double reflectance = 0.92;
      r.number(node, p, "plate_reflectance", &reflectance, false, 0, 1);
      const YamlNode* grid = r.entry(node, p, "grid", true);
      if (grid == nullptr || !readGrid(r, *grid, joinPath(p, "grid"), &g)) return false;
      if (!addGridAt(r, *grid, joinPath(p, "grid"), g, Pose::Identity(), 0, 0, reflectance, &t)) return false;
    } else if (kind == "box") {
      t.kind = TargetKind::kBox;
      if (!readBox(r, node, p, &t)) return false;
    } else if (kind == "stewart_top") {
      t.kind = TargetKind::kStewartTop;
      if (!readStewartTop(r, node, p, &t)) return false;
    } else if (kind == "markers") {
      t.kind = TargetKind::kMarkers;
      t.marker_quiet_zone_cells = 1.0;
      if (!readMarkerList(r, node, p, &t)) return false;
    } else {
      return r.fail(*node.find("kind"), joinPath(p, "kind"),
                    "must be board, box, stewart_top or markers (got '" + kind + "')");
    }
    if (const YamlNode* m = r.entry(node, p, "marker_reflectance", false)) {
      const std::string mp = joinPath(p, "marker_reflectance");
      if (!r.mapping(*m, mp, {"black", "white"})) return false;
      r.number(*m, mp, "black", &t.marker_black, false, 0, 1);
      r.number(*m, mp, "white", &t.marker_white, false, 0, 1);
      if (!r.failed() && !(t.marker_white > t.marker_black))
        return r.fail(*m, mp, "white must be above black");
    }
    if (const YamlNode* e = r.entry(node, p, "placement_error", false)) {
      const std::string ep = joinPath(p, "placement_error");
      double sigma_deg = 0.0;
      if (!r.mapping(*e, ep, {"sigma_m", "sigma_deg"})) return false;
      r.number(*e, ep, "sigma_m", &t.placement_sigma_m, false, 0, 1);
      r.number(*e, ep, "sigma_deg", &sigma_deg, false, 0, 90);
      t.placement_sigma_rad = sigma_deg * kDegToRad;
    }
    const YamlNode* traj = r.entry(node, p, "trajectory", true);
    if (traj == nullptr ||
        !readTrajectory(r, *traj, joinPath(p, "trajectory"), spec->camera.frame_rate_hz, &t))
      return false;
    spec->frames = std::max(spec->frames, static_cast<int>(t.trajectory.size()));
    spec->targets.push_back(std::move(t));
  }
  return !r.failed();
}

}  // namespace fidpose::scenario
