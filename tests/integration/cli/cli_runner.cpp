// SPDX-License-Identifier: Apache-2.0
#include "cli_runner.hpp"
#include "support/test_paths.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

CliResult runProgram(const std::string& program, const std::vector<std::string>& args, int time_limit_s) {
  static int counter = 0;
  std::string io_name = "io_";
  io_name += std::to_string(counter++);
  const std::filesystem::path io = scratchDir(io_name);
  std::string command;
  if (time_limit_s > 0) command = "timeout -s KILL " + std::to_string(time_limit_s) + " ";
  command += shellQuote(program);
  for (const std::string& arg : args) {
    command += ' ';
    command += shellQuote(arg);
  }
  command += " </dev/null >";
  command += shellQuote((io / "stdout").string());
  command += " 2>";
  command += shellQuote((io / "stderr").string());
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  result.out = readFile(io / "stdout");
  result.err = readFile(io / "stderr");
  return result;
}

CliResult runFidpose(const std::vector<std::string>& args) { return runProgram(FIDPOSE_CLI_BINARY, args); }

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  out.close();
  if (!out) throw std::runtime_error("cannot write the test file '" + path.string() + "'");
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
