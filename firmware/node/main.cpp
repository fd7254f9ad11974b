// SPDX-License-Identifier: Apache-2.0
// fidpose-node: the onboard program. See firmware/README.md for the command line and the config.
#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <time.h>

#include "firmware/map/map_store_files.hpp"
#include "firmware/node/config_check.hpp"
#include "firmware/node/node_app.hpp"
#include "firmware/node/node_config.hpp"
#include "firmware/node/stop_signals.hpp"
#include "platform/clock/monotonic_clock.hpp"

namespace {

constexpr const char* kUsage =
    "usage: fidpose-node --config FILE [--frames N] [--check-config] [--help]\n"
    "       fidpose-node --config FILE --provision --seq-floor N|now [--force]\n"
    "  --config FILE    the node's YAML config (firmware/README.md; examples in firmware/config/)\n"
    "  --frames N       stop after N processed frames (default: run until SIGTERM or SIGINT)\n"
    "  --check-config   parse and check the config and open and check every file it names (calibration,\n"
    "                   initial map, keys, the store's folder), print the result and exit\n"
    "  --provision      write an empty map store (map.store) and exit; the node refuses to start without\n"
    "                   one. --seq-floor: every upload must carry a sender_seq above it (0 for a node that\n"
    "                   never accepted one; after a store loss, above every sequence ever signed for it,\n"
    "                   'now' = wall-clock microseconds, above all that fidpose map upload signed before)\n"
    "  --force          replace an existing store (keeping the highest floors it can still read)\n"
    "  --help           this text\n";

void printLines(const std::string& text) {
  if (text.empty()) return;
  std::fputs(text.c_str(), stderr);
  if (text.back() != '\n') std::fputc('\n', stderr);
}

/// Parses --seq-floor's value: a non-negative integer, or "now" (CLOCK_REALTIME in microseconds, the clock
/// `fidpose map upload` takes its default sequences from). False when it is neither.
bool parseSeqFloor(const char* text, std::int64_t* floor) {
  if (std::strcmp(text, "now") == 0) {
    timespec now{};
    if (::clock_gettime(CLOCK_REALTIME, &now) != 0) return false;
    *floor = static_cast<std::int64_t>(now.tv_sec) * 1000000 + now.tv_nsec / 1000;
    return true;
  }
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text, &end, 10);
  if (end == text || *end != '\0' || value < 0 || errno == ERANGE) return false;
  *floor = value;
  return true;
}

/// --provision: writes the empty store of `config`. The exit status.
int provisionStore(const std::string& config_path, const fidpose::node::NodeConfig& config,
                   std::int64_t seq_floor, bool force) {
  fidpose::node::MapStore store;
  store.init(config.map.store_path, nullptr);
  fidpose::node::SequenceFloors floors;
  floors.raiseAll(seq_floor);
  fidpose::node::SequenceFloors written;
  std::string error;
  if (!store.provision(floors, force, &written, &error).ok()) {
    std::fprintf(stderr, "fidpose-node: config '%s': %s\n", config_path.c_str(), error.c_str());
    return 1;
  }
  std::fprintf(stdout,
               "fidpose-node: map store '%s' provisioned: no upload yet, sequence floor %lld for every key",
               config.map.store_path.c_str(), static_cast<long long>(written.allKeys()));
  for (std::size_t i = 0; i < written.size(); ++i) {
    std::fprintf(stdout, ", %lld for key id %d", static_cast<long long>(written.ownFloor(i)),
                 static_cast<int>(written.keyId(i)));
  }
  std::fputc('\n', stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  unsigned long long max_frames = 0;
  bool check_only = false;
  bool provision = false;
  bool force = false;
  bool have_floor = false;
  std::int64_t seq_floor = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg == "--check-config") {
      check_only = true;
    } else if (arg == "--provision") {
      provision = true;
    } else if (arg == "--force") {
      force = true;
    } else if (arg == "--seq-floor" && i + 1 < argc) {
      const char* text = argv[++i];
      if (!parseSeqFloor(text, &seq_floor)) {
        std::fprintf(stderr,
                     "fidpose-node: --seq-floor: expected a non-negative integer or 'now', not '%s'\n", text);
        return 2;
      }
      have_floor = true;
    } else if (arg == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (arg == "--frames" && i + 1 < argc) {
      const char* text = argv[++i];
      char* end = nullptr;
      max_frames = std::strtoull(text, &end, 10);
      if (end == text || *end != '\0' || text[0] == '-' || max_frames == 0) {
        std::fprintf(stderr, "fidpose-node: --frames: expected a positive integer, not '%s'\n", text);
        return 2;
      }
    } else {
      std::fprintf(stderr, "fidpose-node: unknown or incomplete argument '%s'\n%s", arg.c_str(), kUsage);
      return 2;
    }
  }
  if (config_path.empty()) {
    std::fprintf(stderr, "fidpose-node: --config FILE is required\n%s", kUsage);
    return 2;
  }

  if (provision != have_floor || (force && !provision)) {
    std::fprintf(stderr,
                 "fidpose-node: --provision needs --seq-floor N|now (and --seq-floor and --force go "
                 "with --provision)\n%s",
                 kUsage);
    return 2;
  }

  fidpose::node::NodeConfig config;
  std::string error;
  if (!fidpose::node::loadNodeConfig(config_path, &config, &error)) {
    std::fprintf(stderr, "fidpose-node: config %s\n", error.c_str());
    return 1;
  }
  if (provision) return provisionStore(config_path, config, seq_floor, force);
  if (check_only) {
    // Every file the config names, opened and checked as the start reads it (nothing is created).
    const fidpose::node::ConfigFilesCheck files = fidpose::node::checkConfigFiles(config);
    for (const std::string& line : files.errors)
      std::fprintf(stderr, "fidpose-node: config '%s': %s\n", config_path.c_str(), line.c_str());
    if (!files.ok()) return 1;
    std::string checked;
    for (const std::string& note : files.notes) checked += "; " + note;
    std::fprintf(stdout, "fidpose-node: config '%s' is valid (backend %s%s)\n", config_path.c_str(),
                 fidpose::node::cameraBackendName(config.camera.backend), checked.c_str());
    return 0;
  }

  // SIGTERM and SIGINT are taken by this thread with sigtimedwait; every thread started later inherits
  // the mask, so no frame-path thread is interrupted.
  if (!fidpose::node::blockStopSignals()) {
    std::fprintf(stderr, "fidpose-node: cannot block SIGTERM/SIGINT\n");
    return 1;
  }
  fidpose::node::NodeApp app;
  if (!app.init(config, max_frames, &error)) {
    std::fprintf(stderr, "fidpose-node: %s\n", error.c_str());
    return 1;
  }
  printLines(app.initWarnings());
  std::string warnings;
  if (!app.start(&warnings, &error)) {
    std::fprintf(stderr, "fidpose-node: %s\n", error.c_str());
    return 1;
  }
  std::fprintf(stderr, "%s\n", app.startLine().c_str());
  printLines(warnings);

  // The wait is short next to the health period, and the pipeline's capture wait is at most one frame
  // period, so a stop request ends the run within about one frame period.
  const int wait_ms = std::min(10, app.captureTimeoutMs());
  int signal = 0;
  while (signal == 0 && !app.finished()) {
    signal = fidpose::node::waitStopSignal(wait_ms);
    app.tick(fidpose::platform::monotonicNs());
  }
  app.stop();
  std::fprintf(stderr, "%s\n", app.summaryLine(fidpose::platform::monotonicNs()).c_str());
  return 0;
}
