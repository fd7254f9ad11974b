// SPDX-License-Identifier: Apache-2.0
// Small markers seen steeply: their cells are foreshortened to under two pixels across the sides that
// face the tilt, so the black border's inner edge blurs into the band the outer edge is fitted in. The
// corners must stay within their reported uncertainty: over many noise realisations of one rendered
// frame (supersampled, so the truth is exact), the mean corner error (the bias) is below the reported
// sigma and the corners' NEES is near 2 (its expectation for an honest 2D covariance).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "detect/detector.hpp"
#include "image/image_buffer.hpp"
#include "scenario/scenario_renderer.hpp"
#include "scenario/scene_file.hpp"

using namespace fidpose;

namespace {

struct CornerStats {
  int detected = 0;
  double bias_rms_px = 0.0;   ///< RMS over the 8 coordinates of their mean error
  double sigma_rms_px = 0.0;  ///< RMS of the reported corner sigmas
  double nees = 0.0;          ///< mean over corners and realisations of e^T C^-1 e
};

// One 6x6 marker of `side_m` with a one-cell quiet zone on a slightly darker plate, 1 m away, tilted by
// `tilt_deg`; a sharp sensor (0.6 px blur) with read noise, `realisations` noise draws.
CornerStats measure(double side_m, double tilt_deg, int realisations) {
  char text[1024];
  std::snprintf(
      text, sizeof text,
      "fidpose_scene: 1\n"
      "name: steep\n"
      "camera:\n"
      "  resolution: [640, 480]\n"
      "  fx: 900\n"
      "  supersample: 4\n"
      "  sensor: {blur_sigma_px: 0.6, read_noise_dn: 2}\n"
      "targets:\n"
      "  - name: plate\n"
      "    kind: markers\n"
      "    list:\n"
      "      - {id: 7, dictionary: DICT_6X6_250, side_m: %g, t_m: [0, 0, 0], rpy_deg: [0, 0, 7]}\n"
      "    plates:\n"
      "      - {size_m: [1.0, 1.0], reflectance: 0.85}\n"
      "    trajectory: {kind: static, pose: {t_m: [0, 0, 1.0], rpy_deg: [180, %g, 0]}, frames: 1}\n",
      side_m, tilt_deg);
  SceneSpec spec;
  const ParseError e = parseSceneFile(text, &spec);
  INFO(e.toString());
  REQUIRE(e.ok());
  const CameraModel camera = spec.camera.pipeline_camera.toCameraModel();
  Detector detector;
  REQUIRE(detector.init(DetectorLimits{}, DetectorParams{}).ok());
  REQUIRE(detector.setCamera(camera).ok());
  ScenarioRenderer renderer;
  REQUIRE(renderer.init(spec).ok());
  REQUIRE(renderer.renderFrame(0).ok());
  REQUIRE(renderer.markerTruth().size() == 1);
  const MarkerTruth& truth = renderer.markerTruth()[0];
  ImageBuffer image(camera.width(), camera.height());
  double sum[4][2] = {};
  double sigma2 = 0.0;
  CornerStats s;
  for (int k = 1; k <= realisations; ++k) {
    REQUIRE(renderer.exposeFrame(k, image.mut()).ok());
    REQUIRE(detector.detect(image.view()).ok());
    if (detector.markers().size() != 1 || detector.markers()[0].id != 7) continue;
    const MarkerDetection& d = detector.markers()[0];
    ++s.detected;
    for (int c = 0; c < 4; ++c) {
      const double ex = d.corners[c].x - truth.corners[c].x;
      const double ey = d.corners[c].y - truth.corners[c].y;
      sum[c][0] += ex;
      sum[c][1] += ey;
      sigma2 += d.corner_sigma_px[c] * d.corner_sigma_px[c];
      const double* cv = d.corner_cov_px2[c];
      s.nees += (cv[2] * ex * ex - 2.0 * cv[1] * ex * ey + cv[0] * ey * ey) / (cv[0] * cv[2] - cv[1] * cv[1]);
    }
  }
  if (s.detected == 0) return s;
  double bias2 = 0.0;
  for (const auto& c : sum) bias2 += (c[0] * c[0] + c[1] * c[1]) / (s.detected * s.detected);
  s.bias_rms_px = std::sqrt(bias2 / 8.0);
  s.sigma_rms_px = std::sqrt(sigma2 / (4.0 * s.detected));
  s.nees /= 4.0 * s.detected;
  return s;
}

}  // namespace

TEST_CASE("small markers seen at 60-65 deg keep their corners within the reported sigma", "[detect]") {
  // A 30 mm marker at 1 m: cells of 3.4 px, foreshortened to 1.7 px at 60 deg and 1.4 px at 65 deg.
  constexpr int kRealisations = 40;
  for (const double tilt : {60.0, 65.0}) {
    const CornerStats s = measure(0.03, tilt, kRealisations);
    CAPTURE(tilt, s.detected, s.bias_rms_px, s.sigma_rms_px, s.nees);
    REQUIRE(s.detected == kRealisations);
    CHECK(s.bias_rms_px < 0.8 * s.sigma_rms_px);
    CHECK(s.nees < 3.2);
  }
}
