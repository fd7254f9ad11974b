// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/realtime.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace fidpose::node {

namespace {

void appendWarning(std::string* warnings, const std::string& text) {
  if (warnings == nullptr) return;
  if (!warnings->empty()) warnings->push_back('\n');
  warnings->append(text);
}

}  // namespace

bool applyThreadScheduling(pthread_t thread, const char* thread_name, int rt_priority, int cpu,
                           std::string* warnings) {
  bool all = true;
  if (rt_priority > 0) {
    sched_param param{};
    param.sched_priority = rt_priority;
    const int rc = pthread_setschedparam(thread, SCHED_FIFO, &param);
    if (rc != 0) {
      appendWarning(warnings,
                    std::string("warning: ") + thread_name + " thread: pipeline.rt_priority " +
                        std::to_string(rt_priority) + " (SCHED_FIFO) refused: " + std::strerror(rc) +
                        (rc == EPERM ? " (needs CAP_SYS_NICE or LimitRTPRIO); normal scheduling kept"
                                     : "; normal scheduling kept"));
      all = false;
    }
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(cpu), &set);
    const int rc = pthread_setaffinity_np(thread, sizeof set, &set);
    if (rc != 0) {
      appendWarning(warnings, std::string("warning: ") + thread_name + " thread: pipeline.cpu " +
                                  std::to_string(cpu) + " refused: " + std::strerror(rc) +
                                  "; left on any CPU");
      all = false;
    }
  }
  return all;
}

bool lockAllMemory(std::string* warnings) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return true;
  const int err = errno;
  appendWarning(warnings,
                std::string("warning: pipeline.mlockall refused: ") + std::strerror(err) +
                    (err == EPERM || err == ENOMEM ? " (needs CAP_IPC_LOCK or LimitMEMLOCK=infinity)" : "") +
                    "; memory not locked");
  return false;
}

long long residentBytes() {
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  char buf[128];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return -1;
  buf[n] = '\0';
  // statm: size resident shared text lib data dt, in pages.
  char* end = nullptr;
  std::strtoll(buf, &end, 10);
  if (end == buf) return -1;
  char* end2 = nullptr;
  const long long resident_pages = std::strtoll(end, &end2, 10);
  if (end2 == end) return -1;
  const long page = sysconf(_SC_PAGESIZE);
  return page > 0 ? resident_pages * page : -1;
}

}  // namespace fidpose::node
