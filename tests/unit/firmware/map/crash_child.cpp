// SPDX-License-Identifier: Apache-2.0
// The program the crash test kills: a MapManager on the store given, handling a stream of signed uploads
// that alternate two maps (odd sequences map A, even ones map B), each with version = sender_seq, until it
// is killed. It continues above the store's replay floor (the sequence of the map it holds, or of the
// upload that was being written when it was killed: MapStore::write raises the floor first), writes one byte
// "R" to stdout once init is done, and exits with status 2 (never reached when all goes well) when an upload
// is refused.
//
//   firmware_map_crash_child STORE_DIR MARKERS
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

#include "upload_fixture.hpp"

using namespace fidpose;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: firmware_map_crash_child STORE_DIR MARKERS\n");
    return 1;
  }
  const std::string dir = argv[1];
  const int markers = std::atoi(argv[2]);
  test::TestNode node(dir, static_cast<std::size_t>(markers));
  if (const Status s = node.init(); !s.ok()) {
    std::fprintf(stderr, "crash child: init failed: %s\n", std::string(node.manager.lastError()).c_str());
    return 1;
  }
  platform::HmacKey key;
  test::makeKey(0x42, &key);
  if (::write(STDOUT_FILENO, "R", 1) != 1) return 1;
  const std::int64_t floor = test::loadStoredState(node.config.store_path).floor;
  for (std::int64_t seq = std::max<std::int64_t>(node.version, floor) + 1; seq < 1000000; ++seq) {
    const map_upload_t upload =
        test::makeUpload(markers, seq % 2 == 1 ? 0 : 1, seq, static_cast<std::int32_t>(seq));
    map_ack_t ack{};
    node.manager.handleUpload(test::signUpload(upload, key), &ack);
    if (!ack.accepted) {
      std::fprintf(stderr, "crash child: upload %lld refused (reason %d)\n", static_cast<long long>(seq),
                   static_cast<int>(ack.reason));
      return 2;
    }
    node.manager.takePending(&node.active, &node.version);
  }
  return 0;
}
