// SPDX-License-Identifier: Apache-2.0
// The node's YAML config: every example file parses; unknown keys, bad values and missing required keys
// are refused with an error that names the key path.
#include <catch2/catch.hpp>

#include <string>

#include "firmware/node/node_config.hpp"
#include "support/test_paths.hpp"

using namespace fidpose;
using namespace fidpose::node;

namespace {

std::string parseError(const std::string& text) {
  NodeConfig config;
  return parseNodeConfig(text, "/etc/fidpose/", &config).message;
}

const char* kMinimalSim = "camera: {backend: sim}\n";

}  // namespace

TEST_CASE("every example config parses", "[firmware_node][config]") {
  const std::string dir = (fidpose::test::sourceDir() / "firmware/config").string();
  for (const char* name : {"node-sim.yaml", "node-v4l2.yaml", "node-libcamera.yaml", "node-lcm.yaml"}) {
    INFO(name);
    NodeConfig config;
    std::string error;
    CHECK(loadNodeConfig(dir + "/" + name, &config, &error));
    CHECK(error.empty());
  }
  NodeConfig v4l2;
  std::string error;
  REQUIRE(loadNodeConfig(dir + "/node-v4l2.yaml", &v4l2, &error));
  CHECK(v4l2.camera.backend == CameraBackend::kV4l2);
  CHECK(v4l2.camera.v4l2.width == 1280);
  CHECK(v4l2.camera.v4l2.pixel_format == "GREY");
  CHECK(v4l2.calibration_path == dir + "/camera.yaml");  // relative to the file's folder
  CHECK(v4l2.map.initial_map_path == dir + "/map.yaml");
  CHECK(v4l2.map.store_path == "/var/lib/fidpose/map.store");  // absolute stays
  CHECK_FALSE(v4l2.map.store_provision_auto);  // a flying node is provisioned with --provision
  CHECK(v4l2.pipeline.rt_priority == 50);
  CHECK(v4l2.pipeline.mlockall);
  CHECK(v4l2.pipeline.thumbnail_period_s == 2.0);
  CHECK(v4l2.camera.v4l2.sharpness == 0);  // the camera's sharpening off: the corner model has no overshoot

  NodeConfig libcamera;
  REQUIRE(loadNodeConfig(dir + "/node-libcamera.yaml", &libcamera, &error));
  CHECK(libcamera.camera.backend == CameraBackend::kLibcamera);
  CHECK(libcamera.lcm.prefix == "CAM1");
  CHECK(libcamera.camera.libcamera.reopen_interval_ms == 500);
  CHECK(libcamera.camera.libcamera.sharpness == 0.0);
  CHECK(libcamera.detector.params.dictionaries[0] == DictionaryId::DICT_APRILTAG_36h11);
}

TEST_CASE("a minimal sim config takes the defaults", "[firmware_node][config]") {
  NodeConfig config;
  REQUIRE(parseNodeConfig(kMinimalSim, "", &config).ok());
  CHECK(config.camera.backend == CameraBackend::kSim);
  CHECK(config.pipeline.ring_frames == 2);
  CHECK(config.tracking.window_frames == 8);
  CHECK(config.detector.params.dictionary_count == 1);
  CHECK(config.lcm.url == "udpm://239.255.76.67:7667?ttl=0");
  CHECK(config.captureBuffers() == 4);
  CHECK_FALSE(config.map.store_provision_auto);
  CHECK(config.pipeline.timestamp_window_past_ms == 1000);
  CHECK(config.pipeline.timestamp_window_future_ms == 10);
}

TEST_CASE("values are read into the config", "[firmware_node][config]") {
  NodeConfig config;
  const char* text =
      "camera:\n  backend: v4l2\n  v4l2: {device: /dev/video2, width: 640, height: 480, fps: 60, buffers: "
      "6}\n"
      "calibration: cam.yaml\nmap: {initial: m.yaml, key: \"\", key_id: 3}\n"
      "detector: {dictionaries: [DICT_4X4_50, DICT_APRILTAG_36h11], dots: true, tone_gamma: 2.2, "
      "max_markers: "
      "32}\n"
      "tracking: {window_frames: 4, accel_psd: 2e-2}\n"
      "pipeline: {ring_frames: 4, health_period_s: 0.5, publish_detections: false,\n"
      "  timestamp_window_past_ms: 250, timestamp_window_future_ms: 0}\n";
  REQUIRE(parseNodeConfig(text, "/cfg", &config).ok());
  CHECK(config.camera.v4l2.device == "/dev/video2");
  CHECK(config.camera.v4l2.width == 640);
  CHECK(config.camera.v4l2.fps == 60.0);
  CHECK(config.calibration_path == "/cfg/cam.yaml");
  CHECK(config.map.key_path.empty());
  CHECK(config.map.key_id == 3);
  CHECK(config.detector.params.dictionary_count == 2);
  CHECK(config.detector.params.dictionaries[1] == DictionaryId::DICT_APRILTAG_36h11);
  CHECK(config.detector.params.detect_dots);
  CHECK(config.detector.params.tone_gamma == 2.2);
  CHECK(config.tracking.max_markers == 32);
  CHECK(config.tracking.window_frames == 4);
  CHECK(config.tracking.accel_psd == 2e-2);
  CHECK(config.pipeline.ring_frames == 4);
  CHECK_FALSE(config.pipeline.publish_detections);
  CHECK(config.pipeline.timestamp_window_past_ms == 250);
  CHECK(config.pipeline.timestamp_window_future_ms == 0);
}

TEST_CASE("the map upload keys are read: node id, two keys, credentials, the ack rate",
          "[firmware_node][config]") {
  NodeConfig config;
  REQUIRE(parseNodeConfig("camera: {backend: sim}\nmap: {node_id: 12, key: credential:map-key, key_id: 4, "
                          "next_key: next.hex, next_key_id: 5, max_acks_per_s: 3}\n",
                          "/cfg", &config)
              .ok());
  CHECK(config.map.node_id == 12);
  CHECK(config.map.key_path == "credential:map-key");  // resolved when the key is read, not here
  CHECK(config.map.key_id == 4);
  CHECK(config.map.next_key_path == "/cfg/next.hex");
  CHECK(config.map.next_key_id == 5);
  CHECK(config.map.max_acks_per_s == 3);
  NodeConfig defaults;
  REQUIRE(parseNodeConfig(kMinimalSim, "", &defaults).ok());
  CHECK(defaults.map.node_id == kDefaultNodeId);
  CHECK(defaults.map.key_path.empty());
  CHECK(defaults.map.next_key_path.empty());
  CHECK(parseError("camera: {backend: sim}\nmap: {node_id: 0}\n").rfind("map.node_id:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\nmap: {key_id: 0}\n").rfind("map.key_id:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\nmap: {key: k, next_key: n, next_key_id: 1}\n")
            .rfind("map.next_key_id: must differ from key_id (1)", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\nmap: {key: \"credential:\"}\n")
            .rfind("map.key: credential:NAME", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\nmap: {key: credential:a/b}\n").rfind("map.key:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\nmap: {max_acks_per_s: 0}\n").rfind("map.max_acks_per_s:", 0) ==
        0);
}

TEST_CASE("unknown keys are errors naming the key", "[firmware_node][config]") {
  CHECK(parseError("camera: {backend: sim}\ncamrea: 1\n").rfind("camrea: unknown key", 0) == 0);
  CHECK(parseError("camera: {backend: sim, sim: {paced: true, pace: 1}}\n")
            .rfind("camera.sim.pace: unknown key", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\npipeline: {ring: 2}\n").rfind("pipeline.ring: unknown key", 0) ==
        0);
  CHECK(parseError("camera:\n  backend: v4l2\n  v4l2:\n    widht: 640\ncalibration: c\nmap: {initial: m}\n")
            .find("camera.v4l2.widht: unknown key") == 0);
}

TEST_CASE("bad values are errors naming the key and the range", "[firmware_node][config]") {
  const std::string v4l2 =
      "camera:\n  backend: v4l2\n  v4l2: {width: 9000}\ncalibration: c\nmap: {initial: m}\n";
  const std::string e = parseError(v4l2);
  CHECK(e.rfind("camera.v4l2.width: must be an integer in [16, 8192], not '9000'", 0) == 0);
  CHECK(e.find("line 3") != std::string::npos);
  CHECK(parseError("camera: {backend: usb}\n").rfind("camera.backend: must be one of v4l2", 0) == 0);
  CHECK(parseError("camera: {backend: libcamera, libcamera: {reopen_interval_ms: 5}}\ncalibration: c\nmap: "
                   "{initial: m}\n")
            .rfind("camera.libcamera.reopen_interval_ms: must be an integer in [10, 60000], not '5'", 0) ==
        0);
  CHECK(parseError("camera: {backend: libcamera, libcamera: {sharpness: 20}}\ncalibration: c\nmap: "
                   "{initial: m}\n")
            .rfind("camera.libcamera.sharpness: must be a number in [-1, 16]", 0) == 0);
  CHECK(parseError("camera: {backend: v4l2, v4l2: {sharpness: -2}}\ncalibration: c\nmap: {initial: m}\n")
            .rfind("camera.v4l2.sharpness: must be an integer in [-1, 1000000]", 0) == 0);
  CHECK(parseError("camera: {backend: sim, sim: {paced: yes}}\n")
            .rfind("camera.sim.paced: must be true or false", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\ntracking: {window_frames: 0}\n")
            .rfind("tracking.window_frames:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\ntracking: {accel_psd: 0}\n")
            .rfind("tracking.accel_psd: must be", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\ntracking: {roi_margin_px: abc}\n")
            .rfind("tracking.roi_margin_px:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\npipeline: {rt_priority: 100}\n")
            .rfind("pipeline.rt_priority:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\npipeline: {health_period_s: 0}\n")
            .rfind("pipeline.health_period_s:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\npipeline: {timestamp_window_past_ms: -1}\n")
            .rfind("pipeline.timestamp_window_past_ms: must be an integer in [0, 3600000]", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\npipeline: {timestamp_window_future_ms: 1e9}\n")
            .rfind("pipeline.timestamp_window_future_ms:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\ndetector: {dictionaries: [DICT_7X7_9]}\n")
            .rfind("detector.dictionaries: unknown dictionary 'DICT_7X7_9'", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\ndetector: {dictionaries: []}\n")
            .rfind("detector.dictionaries:", 0) == 0);
  CHECK(
      parseError("camera: {backend: sim}\ndetector: {max_markers: -3}\n").rfind("detector.max_markers:", 0) ==
      0);
  CHECK(parseError("camera: {backend: sim}\ndetector: {tone_gamma: 7}\n").rfind("detector.tone_gamma:", 0) ==
        0);
  CHECK(parseError("camera: {backend: sim}\nlcm: {prefix: \"1bad\"}\n").rfind("lcm.prefix:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\nlcm: {url: nowhere}\n").rfind("lcm.url:", 0) == 0);
  CHECK(parseError("camera: {backend: sim}\nmap: {store: \"\"}\n").rfind("map.store: must not be empty", 0) ==
        0);
  CHECK(parseError("camera: {backend: sim}\nmap: {max_markers: 5000}\n").rfind("map.max_markers:", 0) == 0);
  CHECK(
      parseError("camera: {backend: sim}\nmap: {store_provision: yes}\n").rfind("map.store_provision:", 0) ==
      0);
  CHECK(parseError("camera: {backend: sim}\npipeline: [1, 2]\n").rfind("pipeline: must be a mapping", 0) ==
        0);
  CHECK(parseError("camera: {backend: sim}\npipeline: {ring_frames: 3}\n")
            .rfind("pipeline.ring_frames: must be at most camera.sim.buffers - 2 = 2", 0) == 0);
  CHECK(parseError("camera: {backend: sim, sim: {buffers: 1}}\n").rfind("camera.sim.buffers:", 0) == 0);
  CHECK(parseError("camera: {backend: lcm, lcm: {channel: \"\"}}\ncalibration: c\nmap: {initial: m}\n")
            .rfind("camera.lcm.channel: must not be empty", 0) == 0);
}

TEST_CASE("missing required keys are errors naming the key", "[firmware_node][config]") {
  CHECK(parseError("pipeline: {ring_frames: 1}\n").rfind("camera: required key missing", 0) == 0);
  CHECK(parseError("camera: {sim: {}}\n").rfind("camera.backend: required key missing", 0) == 0);
  CHECK(parseError("camera: {backend: v4l2}\nmap: {initial: m.yaml}\n").rfind("calibration: required", 0) ==
        0);
  CHECK(parseError("camera: {backend: libcamera}\ncalibration: c.yaml\n").rfind("map.initial: required", 0) ==
        0);
  CHECK(parseError("").find("camera.backend is required") != std::string::npos);
}

TEST_CASE("a refused config leaves the held config unchanged", "[firmware_node][config]") {
  NodeConfig config;
  REQUIRE(parseNodeConfig("camera: {backend: sim}\npipeline: {ring_frames: 1}\n", "", &config).ok());
  const fidpose::ParseError refused =
      parseNodeConfig("camera: {backend: sim}\npipeline: {ring_frames: 1, cpu: -5}\n", "", &config);
  CHECK(refused.code == fidpose::StatusCode::kParseError);
  CHECK(std::string(refused.path) == "pipeline.cpu");
  CHECK(refused.line == 2);
  CHECK(refused.column == 33);
  CHECK(std::string(refused.message).rfind("pipeline.cpu:", 0) == 0);
  CHECK(config.pipeline.ring_frames == 1);
  CHECK(config.pipeline.cpu == -1);
}

TEST_CASE("a YAML syntax error names line and column", "[firmware_node][config]") {
  const std::string e = parseError("camera:\n  backend: sim\n   bad: [\n");
  CHECK(e.find(" (line ") != std::string::npos);
  NodeConfig config;
  std::string error;
  CHECK_FALSE(loadNodeConfig("/nonexistent/node.yaml", &config, &error));
  CHECK(error.find("/nonexistent/node.yaml") != std::string::npos);
}
