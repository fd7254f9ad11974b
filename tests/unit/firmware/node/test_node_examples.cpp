// SPDX-License-Identifier: Apache-2.0
// The shipped firmware/config/node-v4l2.yaml run as it is for a few frames, on a fake of the V4L2 kernel
// interface standing in for /dev/video0 (tests/unit/platform/capture/v4l2) and with its key read as the
// systemd credential map-key (what LoadCredential= in firmware/systemd/fidpose-node.service provides) and
// its map store provisioned as fidpose-node --provision does.
// node-sim.yaml and node-lcm.yaml run with the real node in tests/integration/node.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "fake_v4l2_device.hpp"
#include "firmware/map/map_store_files.hpp"
#include "firmware/node/node_app.hpp"
#include "firmware/node/node_config.hpp"
#include "platform/clock/monotonic_clock.hpp"
#include "support/private_network.hpp"
#include "support/test_paths.hpp"
#include "upload_fixture.hpp"

using namespace fidpose;
using namespace fidpose::node;

TEST_CASE("the shipped node-v4l2.yaml runs as it is on a fake V4L2 device", "[firmware_node][examples]") {
  if (!test::enterPrivateNetwork()) {
    WARN("cannot create a private network namespace with loopback multicast (needs root): skipped");
    return;
  }
  NodeConfig config;
  std::string error;
  REQUIRE(loadNodeConfig((fidpose::test::sourceDir() / "firmware/config").string() + "/node-v4l2.yaml",
                         &config, &error));
  CHECK(config.map.key_path == "credential:map-key");
  const std::string credentials = test::makeTempDir("credentials");
  test::writeKeyFile(credentials, "map-key", 0x42);
  ::setenv("CREDENTIALS_DIRECTORY", credentials.c_str(), 1);

  // Its store, /var/lib/fidpose/map.store, is provisioned on the target (fidpose-node --provision); here
  // the same provisioning goes into a scratch folder (the one change to the shipped config).
  CHECK_FALSE(config.map.store_provision_auto);
  config.map.store_path = test::makeTempDir("v4l2-state") + "/map.store";
  {
    MapStore store;
    store.init(config.map.store_path, nullptr);
    SequenceFloors floors;
    floors.raiseAll(1000);
    REQUIRE(store.provision(floors, false, nullptr, &error).ok());
  }

  test::FakeV4l2Device device(test::FakeV4l2Spec{});  // /dev/video0, GREY, 1280x960 at 30 fps
  NodeApp app;
  app.setV4l2Syscalls(&device);
  const bool initialised = app.init(config, 10, &error);
  ::unsetenv("CREDENTIALS_DIRECTORY");
  INFO(error);
  REQUIRE(initialised);
  std::string warnings;
  REQUIRE(app.start(&warnings, &error));
  INFO(warnings);
  for (int k = 0; k < 20'000 && !app.finished(); ++k) {
    app.tick(platform::monotonicNs());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  CHECK(app.finished());
  app.stop();
  CHECK(app.stats().frames_processed.load() >= 10);
  CHECK(app.stats().map_version.load() == 1);
  CHECK(app.startLine().find("map version 1 (4 markers)") != std::string::npos);
}

TEST_CASE("the shipped node-libcamera.yaml parses (no camera here to run it)", "[firmware_node][examples]") {
  NodeConfig config;
  std::string error;
  REQUIRE(loadNodeConfig((fidpose::test::sourceDir() / "firmware/config").string() + "/node-libcamera.yaml",
                         &config, &error));
  CHECK(config.map.key_path == "credential:map-key");
  WARN("node-libcamera.yaml: no libcamera camera on this machine (and no fake of it): parsed, not run");
}
