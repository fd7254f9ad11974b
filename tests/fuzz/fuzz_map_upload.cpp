// SPDX-License-Identifier: Apache-2.0
// The node's map upload handler (firmware/map/map_manager.hpp handleUpload) on arbitrary messages. The
// fuzz build compiles platform/crypto with FIDPOSE_FUZZ_SKIP_HMAC, so that a message with any signature
// passes the HMAC check and every check behind it (decode, counts, values, sequence, version, duplicates,
// capacity, the store write) sees fuzzer-made maps (those signed for node 1 under key id 1: the fuzz build
// skips only the HMAC itself). Each input meets a fresh node (a store provisioned empty on a tmpfs folder,
// key id 1, node id 1, room for 64 markers, the ack rate out of the way) and is handled twice. It must never
// crash; a refusal is a refusal (nothing pending); an accepted map is pending with the ack's version; the
// same bytes again are refused (no replay).
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "fidpose/map_upload_t.hpp"
#include "firmware/map/map_manager.hpp"
#include "fuzz_input.hpp"

namespace {

constexpr std::size_t kMaxMarkers = 64;

/// The folder of the node's key and store, made once per process.
const std::string& nodeDir() {
  static const std::string dir = [] {
    const std::string d = "/dev/shm/fidpose_fuzz_upload_" + std::to_string(::getpid());
    ::mkdir(d.c_str(), 0700);
    const std::string key = d + "/key.hex";
    std::ofstream(key) << "# fuzz key\n" << std::string(64, 'a') << "\n";
    ::chmod(key.c_str(), 0600);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  node::MapManagerConfig config;
  config.store_path = nodeDir() + "/map.store";
  config.key_path = nodeDir() + "/key.hex";
  config.key_id = 1;
  config.node_id = 1;
  config.max_markers = kMaxMarkers;
  config.max_acks_per_s = 1000;
  config.store_provision_auto = true;
  std::remove((config.store_path + ".a").c_str());
  std::remove((config.store_path + ".b").c_str());

  node::MapManager manager;
  MarkerMap active;
  FUZZ_CHECK(active.init(kMaxMarkers).ok());
  std::int32_t version = -1;
  FUZZ_CHECK(manager.init(config, &active, &version).ok());

  const std::span<const std::uint8_t> bytes(data, size);
  map_ack_t ack{};
  FUZZ_CHECK(manager.handleUpload(bytes, &ack));  // a fresh node's bucket holds a token
  FUZZ_CHECK(ack.accepted == 0 || ack.accepted == 1);
  FUZZ_CHECK((ack.accepted == 1) == (ack.reason == map_ack_t::REASON_ACCEPTED));
  MarkerMap taken;
  FUZZ_CHECK(taken.init(kMaxMarkers).ok());
  std::int32_t taken_version = -1;
  const bool pending = manager.takePending(&taken, &taken_version);
  FUZZ_CHECK(pending == (ack.accepted == 1));
  if (pending) {
    FUZZ_CHECK(taken_version == ack.version && taken_version > 0);
    FUZZ_CHECK(taken.size() <= kMaxMarkers);
  }

  map_ack_t replay{};
  FUZZ_CHECK(manager.handleUpload(bytes, &replay));
  FUZZ_CHECK(replay.accepted == 0);
  FUZZ_CHECK(!manager.takePending(&taken, &taken_version));
  return 0;
}
