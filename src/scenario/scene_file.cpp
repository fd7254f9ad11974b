// SPDX-License-Identifier: Apache-2.0
#include "scenario/scene_file.hpp"

#include <cmath>
#include <cstdio>

#include "scenario/scene_fields.hpp"
#include "scenario/scene_targets.hpp"
#include "sim/rng.hpp"

namespace fidpose {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kBig = 1e9;

bool readSensor(Fields f, SensorParams* s) {
  f.allowKeys({"black_level", "white_level", "blur_sigma_px", "read_noise_dn", "gain_e_per_dn", "full_well_e",
               "vignetting"});
  f.number("black_level", 0, 255, &s->black_level);
  f.number("white_level", 0, 255, &s->white_level);
  f.number("blur_sigma_px", 0, 8, &s->blur_sigma_px);
  f.number("read_noise_dn", 0, 100, &s->noise_sigma);
  f.number("gain_e_per_dn", 0, 1e6, &s->gain_e_per_dn);
  f.number("full_well_e", 0, 1e9, &s->full_well_e);
  Fields v = f.section("vignetting");
  v.allowKeys({"cos4", "v2", "v4"});
  v.boolean("cos4", &s->vignetting_cos4);
  v.number("v2", -10, 10, &s->vignetting_v2);
  v.number("v4", -10, 10, &s->vignetting_v4);
  if (f.ok() && f.present() && !(s->white_level > s->black_level)) {
    return f.fail("white_level", "must be above black_level");
  }
  return f.ok();
}

/// `key`: 4, 5 or 8 distortion coefficients into dist[0..7] (the rest zero); absent: false without an
/// error and `dist` untouched.
bool readDistortion(Fields& f, std::string_view key, double dist[8]) {
  double d[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int n = 0;
  if (!f.numbers(key, d, 4, 8, &n) || n == 0) return false;
  if (n != 4 && n != 5 && n != 8) {
    return f.fail(key, "must hold 4, 5 or 8 coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]])");
  }
  for (int i = 0; i < 8; ++i) dist[i] = d[i];
  return true;
}

bool readCalibrationError(Fields f, CameraSpec* c) {
  f.allowKeys({"fx_rel", "fy_rel", "cx_px", "cy_px", "distortion"});
  double fx_rel = 0, fy_rel = 0, cx = 0, cy = 0;
  f.number("fx_rel", -0.5, 0.5, &fx_rel);
  f.number("fy_rel", -0.5, 0.5, &fy_rel);
  f.number("cx_px", -1000, 1000, &cx);
  f.number("cy_px", -1000, 1000, &cy);
  PinholeRadtan& p = c->pipeline_camera;
  p = c->camera;
  p.fx *= 1.0 + fx_rel;
  p.fy *= 1.0 + fy_rel;
  p.cx += cx;
  p.cy += cy;
  double dd[8];
  if (readDistortion(f, "distortion", dd)) {
    for (int i = 0; i < 8; ++i) p.dist[i] += dd[i];
  }
  return f.ok();
}

bool readResolution(Fields& f, PinholeRadtan* cam) {
  double wh[2];
  if (!f.require("resolution") || !f.numbers("resolution", wh, 2, 2)) return false;
  if (wh[0] < 16 || wh[1] < 16 || wh[0] > 8192 || wh[1] > 8192 || wh[0] != std::floor(wh[0]) ||
      wh[1] != std::floor(wh[1])) {
    return f.fail("resolution", "must be two whole numbers of pixels in 16..8192");
  }
  cam->width = static_cast<int>(wh[0]);
  cam->height = static_cast<int>(wh[1]);
  return true;
}

bool readCamera(Fields f, CameraSpec* c) {
  f.allowKeys({"resolution", "fx", "fy", "cx", "cy", "distortion", "frame_rate_hz", "exposure_s",
               "motion_samples", "supersample", "pose", "sensor", "calibration_error"});
  PinholeRadtan& cam = c->camera;
  if (!readResolution(f, &cam)) return false;
  f.require("fx");
  f.number("fx", 1, 1e6, &cam.fx);
  cam.fy = cam.fx;
  f.number("fy", 1, 1e6, &cam.fy);
  cam.cx = 0.5 * (cam.width - 1);
  cam.cy = 0.5 * (cam.height - 1);
  f.number("cx", -kBig, kBig, &cam.cx);
  f.number("cy", -kBig, kBig, &cam.cy);
  readDistortion(f, "distortion", cam.dist);
  f.number("frame_rate_hz", 0.01, 10000, &c->frame_rate_hz);
  f.number("exposure_s", 0, 10, &c->exposure_s);
  f.integer("motion_samples", 1, 63, &c->motion_samples);
  f.integer("supersample", 1, kMaxSupersample, &c->supersample);
  if (!f.ok()) return false;
  const std::int64_t k = c->supersample;
  const std::int64_t supersampled = std::int64_t{cam.width} * cam.height * k * k;
  if (supersampled > kMaxSceneSupersampledPixels) {
    char why[256];
    std::snprintf(
        why, sizeof why,
        "%d x %d pixels at supersample %d are %lld supersampled pixels a frame, more than the limit "
        "of %lld (a rendering thread would need over %lld MiB)",
        cam.width, cam.height, c->supersample, static_cast<long long>(supersampled),
        static_cast<long long>(kMaxSceneSupersampledPixels),
        static_cast<long long>(kMaxSceneSupersampledPixels * kRendererBytesPerSupersampledPixel >> 20));
    return f.fail(f.has("supersample") ? "supersample" : "resolution", why);
  }
  if (c->motion_samples % 2 == 0) {
    return f.fail("motion_samples", "must be odd, so that the middle sub-exposure is at the frame time");
  }
  if (c->exposure_s * c->frame_rate_hz > 1.0) return f.fail("exposure_s", "is longer than a frame period");
  if (!readPose(f.section("pose"), &c->T_B_C) || !readSensor(f.section("sensor"), &c->sensor)) return false;
  c->pipeline_camera = cam;
  return readCalibrationError(f.section("calibration_error"), c);
}

bool readBackground(Fields f, Background* b) {
  f.allowKeys({"kind", "reflectance", "amplitude", "slope_per_px", "angle_deg", "cell_px", "octaves",
               "second_reflectance"});
  std::string kind = "uniform";
  f.choice("kind", {"uniform", "gradient", "noise", "checkerboard"}, &kind);
  if (kind == "uniform") b->kind = BackgroundKind::kUniform;
  if (kind == "gradient") b->kind = BackgroundKind::kLinearGradient;
  if (kind == "noise") b->kind = BackgroundKind::kValueNoise;
  if (kind == "checkerboard") b->kind = BackgroundKind::kCheckerboard;
  double angle_deg = 0.0;
  f.number("reflectance", 0, 1, &b->a);
  f.number("amplitude", 0, 1, &b->b);
  f.number("second_reflectance", 0, 1, &b->b);
  f.number("slope_per_px", -1, 1, &b->slope_per_px);
  f.number("angle_deg", -360, 360, &angle_deg);
  f.number("cell_px", 2, 1e5, &b->cell_px);
  f.integer("octaves", 1, 8, &b->octaves);
  b->angle_rad = angle_deg * kDegToRad;
  return f.ok();
}

/// The document's opening: a mapping whose first key is `fidpose_scene`, a version this reader knows.
bool readVersion(const YamlNode& root, Fields& f, ParseError* error) {
  if (!root.isMapping()) {
    *error = ParseError::failure(StatusCode::kParseError, root.line, root.column, {},
                                 "a scene file is a mapping that starts with 'fidpose_scene: 1'");
    return false;
  }
  if (root.entries.empty() || root.entries.front().key != "fidpose_scene") {
    *error = ParseError::failure(StatusCode::kParseError, root.line, root.column, {},
                                 "a scene file starts with 'fidpose_scene: 1'");
    return false;
  }
  std::int64_t version = 0;
  if (!f.integer("fidpose_scene", 0, 1000, &version)) return false;
  if (version != 1) return f.fail("fidpose_scene", "unsupported format version " + std::to_string(version));
  return true;
}

}  // namespace

ParseError parseSceneFile(std::string_view text, SceneSpec* out) {
  YamlNode root;
  ParseError error = parseYaml(text, &root);
  if (!error.ok()) return error;
  Fields f(&root, "", &error);
  if (!readVersion(root, f, &error)) return error;
  SceneSpec spec;
  f.allowKeys({"fidpose_scene", "name", "seed", "camera", "background", "targets"});
  f.require("name");
  f.text("name", &spec.name, true);
  std::int64_t seed = 1;
  f.integer("seed", 0, std::int64_t{1} << 53, &seed);
  spec.seed = static_cast<std::uint64_t>(seed);
  readCamera(requiredSection(f, "camera", &error), &spec.camera);
  readBackground(f.section("background"), &spec.background);
  readTargets(f, &error, &spec);
  if (!error.ok()) return error;
  // Placement errors: one stream per target, from the scene's seed and the target's position in the list.
  std::uint64_t state = spec.seed ^ 0x5ce9e5eedULL;
  for (TargetSpec& target : spec.targets) applyPlacementError(splitMix64(state), &target);
  *out = std::move(spec);
  return error;
}

}  // namespace fidpose
