// SPDX-License-Identifier: Apache-2.0
// The fidpose host CLI: `fidpose <command> [options]`, like git. Each subcommand lives in its own folder
// under tools/; this file only dispatches and turns exceptions into one line and an exit status.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "tools/bench/bench_command.hpp"
#include "tools/common/cli/subcommand.hpp"
#include "tools/common/cli/tool_error.hpp"
#include "tools/demo/demo_command.hpp"
#include "tools/detect/detect_command.hpp"
#include "tools/eval/eval_command.hpp"
#include "tools/map/map_command.hpp"
#include "tools/monitor/monitor_command.hpp"
#include "tools/sim/sim_command.hpp"

namespace fidpose::tools {
namespace {

std::vector<const Subcommand*> subcommands() {
  return {&detectSubcommand(), &simSubcommand(), &evalSubcommand(),   &benchSubcommand(),
          &demoSubcommand(),   &mapSubcommand(), &monitorSubcommand()};
}

void printUsage(std::FILE* out) {
  std::fputs("usage: fidpose <command> [options]\n\ncommands:\n", out);
  for (const Subcommand* c : subcommands()) std::fprintf(out, "  %-8s %s\n", c->name, c->summary);
  std::fputs("\nRun 'fidpose <command> --help' for a command's options.\n", out);
}

int dispatch(int argc, char** argv) {
  if (argc < 2) {
    printUsage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    printUsage(stdout);
    return 0;
  }
  const Subcommand* command = nullptr;
  for (const Subcommand* c : subcommands()) {
    if (name == c->name) command = c;
  }
  if (command == nullptr) {
    std::fprintf(stderr, "fidpose: error: unknown command '%s'\n", name.c_str());
    printUsage(stderr);
    return 2;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    return command->run(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "fidpose %s: error: %s (see 'fidpose %s --help')\n", command->name, e.what(),
                 command->name);
    return 2;
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "fidpose %s: error: OpenCV: %s\n", command->name, e.msg.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fidpose %s: error: %s\n", command->name, e.what());
    return 1;
  }
}

}  // namespace
}  // namespace fidpose::tools

int main(int argc, char** argv) {
  // OpenCV's own log lines (e.g. imread warnings on corrupt files) would add to stderr; the tools report
  // every problem themselves, once per input.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  return fidpose::tools::dispatch(argc, argv);
}
