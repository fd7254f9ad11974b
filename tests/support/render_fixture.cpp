// SPDX-License-Identifier: Apache-2.0
#include "support/render_fixture.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "support/test_paths.hpp"

namespace fidpose::test {

SensorParams standardSensor() {
  SensorParams sensor;
  sensor.blur_sigma_px = 0.6;
  sensor.noise_sigma = 2.0;
  return sensor;
}

PinholeRadtan renderCamera(int width, int height, double focal_px, double k1, double k2, double p1) {
  PinholeRadtan cam = PinholeRadtan::ideal(width, height, focal_px);
  cam.dist[0] = k1;
  cam.dist[1] = k2;
  cam.dist[2] = p1;
  return cam;
}

Eigen::Matrix3d facingRotation(double spin_rad, double tilt_rad, const Eigen::Vector3d& tilt_axis) {
  return (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(tilt_rad, tilt_axis) *
          Eigen::AngleAxisd(spin_rad, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

const CameraModel& boardCamera() {
  static const CameraModel camera = CameraModel::radTan(1280, 960, 1000.0, 1000.0, 639.5, 479.5);
  return camera;
}

Pose boardFacingPose(double distance_m, double tilt_rad) {
  return makePose(facingRotation(0.2, tilt_rad, Eigen::Vector3d::UnitY()),
                  Eigen::Vector3d(0.02, 0.01, distance_m));
}

void addMapMarkers(const MarkerMap& map, const Pose& T_C_T, double quiet_zone_cells, Scene* scene) {
  for (std::size_t i = 0; i < map.size(); ++i) {
    MarkerItem m;
    m.dictionary = map.marker(i).dictionary;
    m.id = map.marker(i).id;
    m.side_m = map.marker(i).side_m;
    m.quiet_zone_cells = quiet_zone_cells;
    m.T_C_M = T_C_T * map.marker(i).T_T_M();
    scene->markers.push_back(m);
  }
}

void addBoardPlate(const Pose& T_C_T, double side_m, double gap_m, Scene* scene) {
  const double hx = 2 * (side_m + gap_m) + side_m / 2 + 0.01;
  const double hy = 1.5 * (side_m + gap_m) + 0.01;
  PolygonItem plate;
  plate.T_C_P = T_C_T;
  plate.first_vertex = static_cast<int>(scene->polygon_vertices.size());
  plate.vertex_count = 4;
  plate.reflectance = 1.0;
  scene->polygon_vertices.push_back({-hx, hy});
  scene->polygon_vertices.push_back({hx, hy});
  scene->polygon_vertices.push_back({hx, -hy});
  scene->polygon_vertices.push_back({-hx, -hy});
  scene->polygons.push_back(plate);
}

std::string shippedSceneText(const std::string& name) {
  std::ifstream in((sourceDir() / "tools/sim/scenes").string() + "/" + name);
  if (!in.good()) return {};
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Status RenderFixture::init(const PinholeRadtan& camera_in, const RendererLimits& limits) {
  camera = camera_in;
  image.allocate(camera.width, camera.height);
  return renderer.init(limits);
}

Status RenderFixture::render(std::uint64_t seed, ImageViewMut out, const RenderParams& params) {
  return renderer.render(scene, camera, sensor, seed, out, params);
}

}  // namespace fidpose::test
