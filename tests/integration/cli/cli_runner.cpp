// SPDX-License-Identifier: Apache-2.0
#include "cli_runner.hpp"
#include "support/test_paths.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fidpose::test {

namespace {

std::string shellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (const char c : arg) {
    if (c == '\'')
      quoted += "'\\''";
    else
      quoted += c;
  }
  return quoted + "'";
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::filesystem::path scratchDir(const std::string& name) {
  // Per process: ctest runs the test cases of this binary as separate processes, in parallel.
  std::string process = "p";
  process += std::to_string(::getpid());
  const std::filesystem::path dir = std::filesystem::path(FIDPOSE_CLI_SCRATCH_DIR) / process / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CliResult runFidpose(const std::vector<std::string>& args) {
  static int counter = 0;
  std::string io_name = "io_";
  io_name += std::to_string(counter++);
  const std::filesystem::path io = scratchDir(io_name);
  std::string command = shellQuote(FIDPOSE_CLI_BINARY);
  for (const std::string& arg : args) {
    command += ' ';
    command += shellQuote(arg);
  }
  command += " >";
  command += shellQuote((io / "stdout").string());
  command += " 2>";
  command += shellQuote((io / "stderr").string());
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  result.out = slurp(io / "stdout");
  result.err = slurp(io / "stderr");
  return result;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

std::vector<tools::JsonValue> jsonLines(const std::string& text) {
  std::vector<tools::JsonValue> out;
  for (const std::string& line : lines(text)) out.push_back(tools::JsonValue::parse(line));
  return out;
}

std::filesystem::path realDir() { return fidpose::test::testDataDir() / "real"; }

}  // namespace fidpose::test
