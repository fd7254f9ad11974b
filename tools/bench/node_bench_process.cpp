// SPDX-License-Identifier: Apache-2.0
#include "tools/bench/node_bench_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "platform/clock/monotonic_clock.hpp"
#include "tools/common/cli/tool_error.hpp"

namespace fidpose::tools {

namespace {

constexpr const char* kNodeName = "fidpose-node";

bool isExecutable(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string findNodeBinary(const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    if (!isExecutable(explicit_path))
      throw ToolError("--node-binary " + explicit_path + ": not an executable file");
    return explicit_path;
  }
  std::string looked;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // The fidpose binary sits in <build>/tools/; walk up so that other layouts of the build tree work too.
    for (std::filesystem::path dir = self.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      const std::filesystem::path candidate = dir / "firmware" / "node" / kNodeName;
      if (isExecutable(candidate)) return candidate.string();
      if (looked.size() < 400) looked += candidate.string() + ", ";
      if (dir == dir.root_path()) break;
    }
  }
  if (const char* path = std::getenv("PATH")) {
    std::stringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
      if (dir.empty()) continue;
      const std::filesystem::path candidate = std::filesystem::path(dir) / kNodeName;
      if (isExecutable(candidate)) return candidate.string();
    }
  }
  throw ToolError(std::string("cannot find ") + kNodeName + " (looked in " + looked +
                  "and PATH); build it (target fidpose-node) or pass --node-binary PATH");
}

ProcessOutcome runPinnedProcess(const std::string& binary, const std::vector<std::string>& args, int cpu,
                                const std::string& log_path, double timeout_s) {
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw ToolError(log_path + ": cannot create (" + std::strerror(errno) + ")");
  std::vector<std::string> argv_text{binary};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  ProcessOutcome outcome;
  const std::int64_t t0 = platform::monotonicNs();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    outcome.output = std::string("fork failed: ") + std::strerror(errno);
    return outcome;
  }
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (::sched_setaffinity(0, sizeof set, &set) != 0) ::_exit(126);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(log_fd);
  outcome.started = true;
  const std::int64_t limit_ns = static_cast<std::int64_t>(timeout_s * 1e9);
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) break;
    if (platform::monotonicNs() - t0 > limit_ns && !outcome.timed_out) {
      ::kill(pid, SIGKILL);
      outcome.timed_out = true;
    }
    const timespec pause{0, 20'000'000};
    ::nanosleep(&pause, nullptr);
  }
  outcome.wall_s = static_cast<double>(platform::monotonicNs() - t0) * 1e-9;
  if (WIFEXITED(status)) {
    outcome.exit_code = WEXITSTATUS(status);
    outcome.started = outcome.exit_code != 126 && outcome.exit_code != 127;
  } else if (WIFSIGNALED(status)) {
    outcome.signal = WTERMSIG(status);
  }
  outcome.output = readFile(log_path);
  if (outcome.exit_code == 126) outcome.output += "(cannot pin to core " + std::to_string(cpu) + ")\n";
  if (outcome.exit_code == 127) outcome.output += "(cannot execute " + binary + ")\n";
  return outcome;
}

std::optional<NodeSummary> parseNodeSummary(const std::string& output) {
  constexpr const char* kPrefix = "fidpose-node summary:";
  const std::size_t at = output.rfind(kPrefix);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t start = at + std::strlen(kPrefix);
  const std::size_t end = output.find('\n', start);
  std::istringstream fields(output.substr(start, end == std::string::npos ? end : end - start));
  std::map<std::string, double> values;
  std::string key, value;
  while (fields >> key >> value) {
    char* stop = nullptr;
    const double v = std::strtod(value.c_str(), &stop);
    if (stop == value.c_str() || *stop != '\0') return std::nullopt;
    values[key] = v;
  }
  for (const char* k : {"frames", "drops", "fps", "latency_p50_us", "latency_p99_us", "cpu_us_per_frame"}) {
    if (values.count(k) == 0) return std::nullopt;
  }
  NodeSummary s;
  s.frames = static_cast<std::uint64_t>(values["frames"]);
  s.drops = static_cast<std::uint64_t>(values["drops"]);
  s.fps = values["fps"];
  s.latency_p50_us = values["latency_p50_us"];
  s.latency_p99_us = values["latency_p99_us"];
  s.cpu_us_per_frame = values["cpu_us_per_frame"];
  return s;
}

ThreadPin::ThreadPin(int cpu) {
  if (::sched_getaffinity(0, sizeof previous_, &previous_) != 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pinned_ = ::sched_setaffinity(0, sizeof set, &set) == 0;
}

ThreadPin::~ThreadPin() {
  if (pinned_) ::sched_setaffinity(0, sizeof previous_, &previous_);
}

std::int64_t threadCpuTimeNs() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace fidpose::tools
