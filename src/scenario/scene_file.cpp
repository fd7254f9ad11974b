// SPDX-License-Identifier: Apache-2.0
#include "scenario/scene_file.hpp"

#include <cmath>

#include "scenario/scene_reader.hpp"
#include "scenario/scene_targets.hpp"
#include "sim/rng.hpp"

namespace fidpose::scenario {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kBig = 1e9;

bool readSensor(SceneReader& r, const YamlNode& node, const std::string& path, sim::SensorParams* s) {
  if (!r.mapping(node, path,
                 {"black_level", "white_level", "blur_sigma_px", "read_noise_dn", "gain_e_per_dn",
                  "full_well_e", "vignetting"})) {
    return false;
  }
  r.number(node, path, "black_level", &s->black_level, false, 0, 255);
  r.number(node, path, "white_level", &s->white_level, false, 0, 255);
  r.number(node, path, "blur_sigma_px", &s->blur_sigma_px, false, 0, 8);
  r.number(node, path, "read_noise_dn", &s->noise_sigma, false, 0, 100);
  r.number(node, path, "gain_e_per_dn", &s->gain_e_per_dn, false, 0, 1e6);
  r.number(node, path, "full_well_e", &s->full_well_e, false, 0, 1e9);
  if (const YamlNode* v = r.entry(node, path, "vignetting", false)) {
    const std::string vp = joinPath(path, "vignetting");
    if (!r.mapping(*v, vp, {"cos4", "v2", "v4"})) return false;
    r.boolean(*v, vp, "cos4", &s->vignetting_cos4, false);
    r.number(*v, vp, "v2", &s->vignetting_v2, false, -10, 10);
    r.number(*v, vp, "v4", &s->vignetting_v4, false, -10, 10);
  }
  if (!r.failed() && !(s->white_level > s->black_level)) {
    return r.fail(node, joinPath(path, "white_level"), "must be above black_level");
  }
  return !r.failed();
}

bool readDistortion(SceneReader& r, const YamlNode& node, const std::string& path, double dist[8]) {
  double d[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int n = 0;
  if (!r.numbers(node, path, d, 8, 4, &n)) return false;
  if (n != 4 && n != 5 && n != 8)
    return r.fail(node, path, "must hold 4, 5 or 8 coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]])");
  for (int i = 0; i < 8; ++i) dist[i] = d[i];
  return true;
}

bool readCalibrationError(SceneReader& r, const YamlNode& node, const std::string& path, CameraSpec* c) {
  if (!r.mapping(node, path, {"fx_rel", "fy_rel", "cx_px", "cy_px", "distortion"})) return false;
  double fx_rel = 0, fy_rel = 0, cx = 0, cy = 0;
  r.number(node, path, "fx_rel", &fx_rel, false, -0.5, 0.5);
  r.number(node, path, "fy_rel", &fy_rel, false, -0.5, 0.5);
  r.number(node, path, "cx_px", &cx, false, -1000, 1000);
  r.number(node, path, "cy_px", &cy, false, -1000, 1000);
  PinholeRadtan& p = c->pipeline_camera;
  p = c->camera;
  p.fx *= 1.0 + fx_rel;
  p.fy *= 1.0 + fy_rel;
  p.cx += cx;
  p.cy += cy;
  if (const YamlNode* d = r.entry(node, path, "distortion", false)) {
    double dd[8];
    if (!readDistortion(r, *d, joinPath(path, "distortion"), dd)) return false;
    for (int i = 0; i < 8; ++i) p.dist[i] += dd[i];
  }
  return !r.failed();
}

bool readCamera(SceneReader& r, const YamlNode& node, const std::string& path, CameraSpec* c) {
  if (!r.mapping(node, path,
                 {"resolution", "fx", "fy", "cx", "cy", "distortion", "frame_rate_hz", "exposure_s",
                  "motion_samples", "supersample", "pose", "sensor", "calibration_error"})) {
    return false;
  }
  const YamlNode* res = r.entry(node, path, "resolution", true);
  if (res == nullptr) return false;
  double wh[2];
  if (!r.numbers(*res, joinPath(path, "resolution"), wh, 2)) return false;
  if (wh[0] < 16 || wh[1] < 16 || wh[0] > 8192 || wh[1] > 8192 || wh[0] != std::floor(wh[0]) ||
      wh[1] != std::floor(wh[1])) {
    return r.fail(*res, joinPath(path, "resolution"), "must be two whole numbers of pixels in 16..8192");
  }
  PinholeRadtan& cam = c->camera;
  cam.width = static_cast<int>(wh[0]);
  cam.height = static_cast<int>(wh[1]);
  r.number(node, path, "fx", &cam.fx, true, 1, 1e6);
  cam.fy = cam.fx;
  r.number(node, path, "fy", &cam.fy, false, 1, 1e6);
  cam.cx = 0.5 * (cam.width - 1);
  cam.cy = 0.5 * (cam.height - 1);
  r.number(node, path, "cx", &cam.cx, false, -kBig, kBig);
  r.number(node, path, "cy", &cam.cy, false, -kBig, kBig);
  if (const YamlNode* d = r.entry(node, path, "distortion", false)) {
    if (!readDistortion(r, *d, joinPath(path, "distortion"), cam.dist)) return false;
  }
  r.number(node, path, "frame_rate_hz", &c->frame_rate_hz, false, 0.01, 10000);
  r.number(node, path, "exposure_s", &c->exposure_s, false, 0, 10);
  r.integer(node, path, "motion_samples", &c->motion_samples, false, 1, 63);
  r.integer(node, path, "supersample", &c->supersample, false, 1, sim::kMaxSupersample);
  if (r.failed()) return false;
  if (c->motion_samples % 2 == 0) {
    return r.fail(*node.find("motion_samples"), joinPath(path, "motion_samples"),
                  "must be odd, so that the middle sub-exposure is at the frame time");
  }
  if (c->exposure_s * c->frame_rate_hz > 1.0) {
    return r.fail(*node.find("exposure_s"), joinPath(path, "exposure_s"), "is longer than a frame period");
  }
  if (const YamlNode* p = r.entry(node, path, "pose", false)) {
    if (!r.pose(*p, joinPath(path, "pose"), &c->T_B_C)) return false;
  }
  if (const YamlNode* s = r.entry(node, path, "sensor", false)) {
    if (!readSensor(r, *s, joinPath(path, "sensor"), &c->sensor)) return false;
  }
  c->pipeline_camera = cam;
  if (const YamlNode* e = r.entry(node, path, "calibration_error", false)) {
    if (!readCalibrationError(r, *e, joinPath(path, "calibration_error"), c)) return false;
  }
  return !r.failed();
}

bool readBackground(SceneReader& r, const YamlNode& node, const std::string& path, sim::Background* b) {
  if (!r.mapping(node, path,
                 {"kind", "reflectance", "amplitude", "slope_per_px", "angle_deg", "cell_px", "octaves",
                  "second_reflectance"})) {
    return false;
  }
  std::string kind = "uniform";
  r.text(node, path, "kind", &kind, false);
  if (kind == "uniform") {
    b->kind = sim::BackgroundKind::kUniform;
  } else if (kind == "gradient") {
    b->kind = sim::BackgroundKind::kLinearGradient;
  } else if (kind == "noise") {
    b->kind = sim::BackgroundKind::kValueNoise;
  } else if (kind == "checkerboard") {
    b->kind = sim::BackgroundKind::kCheckerboard;
  } else {
    return r.fail(*node.find("kind"), joinPath(path, "kind"),
                  "must be uniform, gradient, noise or checkerboard (got '" + kind + "')");
  }
  double angle_deg = 0.0;
  r.number(node, path, "reflectance", &b->a, false, 0, 1);
  r.number(node, path, "amplitude", &b->b, false, 0, 1);
  r.number(node, path, "second_reflectance", &b->b, false, 0, 1);
  r.number(node, path, "slope_per_px", &b->slope_per_px, false, -1, 1);
  r.number(node, path, "angle_deg", &angle_deg, false, -360, 360);
  r.number(node, path, "cell_px", &b->cell_px, false, 2, 1e5);
  r.integer(node, path, "octaves", &b->octaves, false, 1, 8);
  b->angle_rad = angle_deg * kDegToRad;
  return !r.failed();
}

}  // namespace

SceneError parseSceneFile(std::string_view text, SceneSpec* out) {
  YamlNode root;
  const YamlError yaml = parseYaml(text, &root);
  SceneError error;
  if (!yaml.ok()) {
    error.line = yaml.line;
    error.column = yaml.column;
    error.message = yaml.message;
    return error;
  }
  SceneReader r;
  SceneSpec spec;
  if (root.kind != YamlNode::Kind::kMapping) {
    r.fail(root, "", "a scene file is a mapping that starts with 'fidpose_scene: 1'");
    return r.error();
  }
  if (root.entries.empty() || root.entries.front().key != "fidpose_scene") {
    r.fail(root, "", "a scene file starts with 'fidpose_scene: 1'");
    return r.error();
  }
  long long version = 0;
  if (!r.integer(root, "", "fidpose_scene", &version, true, 0, 1000)) return r.error();
  if (version != 1) {
    r.fail(*root.find("fidpose_scene"), "fidpose_scene",
           "unsupported format version " + std::to_string(version));
    return r.error();
  }
  r.mapping(root, "", {"fidpose_scene", "name", "seed", "camera", "background", "targets"});
  r.text(root, "", "name", &spec.name, true);
  long long seed = 1;
  r.integer(root, "", "seed", &seed, false, 0, (1LL << 53));
  spec.seed = static_cast<std::uint64_t>(seed);
  if (const YamlNode* cam = r.entry(root, "", "camera", true)) readCamera(r, *cam, "camera", &spec.camera);
  if (const YamlNode* bg = r.entry(root, "", "background", false))
    readBackground(r, *bg, "background", &spec.background);
  if (const YamlNode* t = r.entry(root, "", "targets", true)) readTargets(r, *t, &spec);
  if (r.failed()) return r.error();
  // Placement errors: one stream per target, from the scene's seed and the target's position in the list.
  std::uint64_t state = spec.seed ^ 0x5ce9e5eedULL;
  for (TargetSpec& target : spec.targets) applyPlacementError(sim::splitMix64(state), &target);
  *out = std::move(spec);
  return error;
}

}  // namespace fidpose::scenario
