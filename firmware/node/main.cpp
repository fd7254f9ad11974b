// fidpose-node: the onboard program. See firmware/README.md for the command line and the config.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "firmware/node/node_app.hpp"
#include "firmware/node/node_config.hpp"
#include "firmware/node/stop_signals.hpp"
#include "platform/clock/monotonic_clock.hpp"

namespace {

constexpr const char* kUsage =
    "usage: fidpose-node --config FILE [--frames N] [--check-config] [--help]\n"
    "  --config FILE    the node's YAML config (firmware/README.md; examples in firmware/config/)\n"
    "  --frames N       stop after N processed frames (default: run until SIGTERM or SIGINT)\n"
    "  --check-config   parse and check the config, print the result and exit\n"
    "  --help           this text\n";

void printLines(const std::string& text) {
  if (text.empty()) return;
  std::fputs(text.c_str(), stderr);
  if (text.back() != '\n') std::fputc('\n', stderr);
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  unsigned long long max_frames = 0;
  bool check_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg == "--check-config") {
      check_only = true;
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

  fidpose::node::NodeConfig config;
  std::string error;
  if (!fidpose::node::loadNodeConfig(config_path, &config, &error)) {
    std::fprintf(stderr, "fidpose-node: config %s\n", error.c_str());
    return 1;
  }
  if (check_only) {
    std::fprintf(stdout, "fidpose-node: config '%s' is valid (backend %s)\n", config_path.c_str(),
                 fidpose::node::cameraBackendName(config.camera.backend));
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
