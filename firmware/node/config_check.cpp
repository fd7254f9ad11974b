// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/config_check.hpp"

#include "firmware/map/map_config_files.hpp"
#include "map/marker_map.hpp"
#include "platform/files/camera_calibration_file.hpp"

namespace fidpose::node {

ConfigFilesCheck checkConfigFiles(const NodeConfig& config) {
  ConfigFilesCheck out;
  std::string error;
  if (!config.calibration_path.empty()) {
    CalibrationOptions options;
    if (config.camera.backend == CameraBackend::kV4l2) {
      options.image_width = config.camera.v4l2.width;
      options.image_height = config.camera.v4l2.height;
    } else if (config.camera.backend == CameraBackend::kLibcamera) {
      options.image_width = config.camera.libcamera.width;
      options.image_height = config.camera.libcamera.height;
    }
    CameraCalibration calibration;
    if (!platform::loadCameraCalibration(config.calibration_path, &calibration, &error, options)) {
      out.errors.push_back("calibration: " + error);
    } else {
      out.notes.push_back("calibration '" + config.calibration_path +
                          "': " + std::to_string(calibration.camera.width()) + "x" +
                          std::to_string(calibration.camera.height()));
    }
  }
  if (!config.map.initial_map_path.empty()) {
    MarkerMap map;
    MarkerMap scratch;
    if (!map.init(config.map.max_markers).ok() || !scratch.init(config.map.max_markers).ok()) {
      out.errors.push_back("map.max_markers: cannot allocate the map");
    } else if (!loadMapFile(config.map.initial_map_path, &map, &scratch, &error).ok()) {
      out.errors.push_back(error);
    } else {
      out.notes.push_back("map.initial '" + config.map.initial_map_path + "': " + std::to_string(map.size()) +
                          " markers, version " + std::to_string(map.version()));
    }
  }
  int keys = 0;
  if (!checkMapKeyFiles(config.map, &keys, &error).ok()) {
    out.errors.push_back(error);
  } else {
    out.notes.push_back(std::to_string(keys) + (keys == 1 ? " key" : " keys") + " read");
  }
  std::string note;
  if (!prepareStoreFolder(config.map.store_path, false, &note, &error).ok()) {
    out.errors.push_back(error);
  } else if (!note.empty()) {
    out.notes.push_back(note + (config.map.store_provision_auto
                                    ? " (the node creates it at start: map.store_provision auto)"
                                    : " (by fidpose-node --provision; the node does not start before)"));
  }
  return out;
}

}  // namespace fidpose::node
