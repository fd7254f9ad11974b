// SPDX-License-Identifier: Apache-2.0
// A node killed with SIGKILL at any moment of an upload restarts with either the old or the new map, never
// a damaged or mixed one, and with a replay floor no lower than that map's sequence (at most the next
// upload's: the store raises the floor before it writes the map). The child program handles a
// stream of uploads alternating two maps; it is killed at random moments (fixed seed), during its start-up,
// and, aimed, while the store is being written: the test watches for the temporary file and kills the child
// the moment it appears. How many of those land inside the write depends on the machine's speed, so the run
// goes on (up to a bound) until enough of them have.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <thread>

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "firmware/map/upload_map.hpp"
#include "platform/store/atomic_file.hpp"
#include "upload_fixture.hpp"

extern char** environ;

using namespace fidpose;

namespace {

constexpr int kMarkers = 300;

/// Starts the child with its stdout on a pipe; the read end in `*out`.
pid_t spawnChild(const std::string& dir, int* out) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  const std::string markers = std::to_string(kMarkers);
  char* argv[] = {const_cast<char*>(FIDPOSE_MAP_CRASH_CHILD), const_cast<char*>(dir.c_str()),
                  const_cast<char*>(markers.c_str()), nullptr};
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, FIDPOSE_MAP_CRASH_CHILD, &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  REQUIRE(rc == 0);
  *out = fds[0];
  return pid;
}

bool exists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}

/// Spins until a temporary file (`a` or `b`) has appeared `count` times (each upload makes two: the floor's
/// and the map's) or the timeout passes; returns with the last one still there, unless it was too quick.
void waitForWrites(const std::string& a, const std::string& b, int count, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  bool present = false;
  while (count > 0 && std::chrono::steady_clock::now() < end) {
    const bool now = exists(a) || exists(b);
    if (now && !present) --count;
    present = now;
  }
}

/// True when the child wrote its "R" within the timeout.
bool waitReady(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) != 1) return false;
  char c = 0;
  return ::read(fd, &c, 1) == 1 && c == 'R';
}

}  // namespace

TEST_CASE("a node killed during uploads restarts with exactly one of the maps sent",
          "[firmware_map][crash]") {
  const std::string dir = test::makeTempDir("crash");
  const std::string store = dir + "/map.store";
  std::mt19937 rng(20261212);
  std::uniform_int_distribution<int> late_us(0, 25000);
  std::uniform_int_distribution<int> early_us(0, 4000);
  std::uniform_int_distribution<int> write_count(0, 5);
  // Each upload writes both generation files in turn (the floor, then the map): either temporary file
  // means a write was under way.
  const std::string temporary_a = platform::temporaryPathFor(store + ".a");
  const std::string temporary_b = platform::temporaryPathFor(store + ".b");
  constexpr int kKills = 64;
  constexpr int kMaxKills = 512;
  constexpr int kWantedDuringWrite = 3;
  std::int64_t last_seq = 0;
  std::int64_t last_floor = 0;
  int kills = 0;
  int kills_during_write = 0;
  int kills_before_ready = 0;
  int restarts_with_store = 0;
  for (int k = 0; k < kMaxKills && (k < kKills || kills_during_write < kWantedDuringWrite); ++k) {
    ++kills;
    int out = -1;
    const pid_t pid = spawnChild(dir, &out);
    if (k % 8 == 0) {
      // During start-up (reading the store) or its first upload.
      std::this_thread::sleep_for(std::chrono::microseconds(early_us(rng)));
      ++kills_before_ready;
    } else {
      const bool ready = waitReady(out, 20000);
      if (!ready) ::kill(pid, SIGKILL);
      REQUIRE(ready);
      if (k % 2 == 1) {
        // Aimed at the write: a temporary file exists from its creation until the rename.
        std::this_thread::sleep_for(std::chrono::microseconds(late_us(rng) / 8));
        // The first to sixth file write of this life: odd ones raise the floor, even ones write the map.
        waitForWrites(temporary_a, temporary_b, 1 + write_count(rng), 2000);
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(late_us(rng)));
      }
    }
    REQUIRE(::kill(pid, SIGKILL) == 0);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    ::close(out);
    INFO("kill " << k);
    // Killed, not exited: the child never saw a refusal (it exits with 2 on one).
    REQUIRE(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == SIGKILL);
    if (exists(temporary_a) || exists(temporary_b)) ++kills_during_write;

    test::TestNode node(dir, kMarkers);
    const Status started = node.init();
    INFO(std::string(node.manager.lastError()));
    REQUIRE(started.ok());
    const test::StoredState stored = test::loadStoredState(store);
    REQUIRE(stored.found);
    // The restart above has met any temporary file the kill left; it goes now, so that the next child's
    // kill is counted, and aimed, by a file of its own.
    ::unlink(temporary_a.c_str());
    ::unlink(temporary_b.c_str());
    const std::int64_t seq = stored.upload_seq;
    // The floor covers the map's upload and at most the one in flight, which came right after the newer of
    // the map and the floor the child started above.
    CHECK(stored.floor >= seq);
    CHECK(stored.floor >= last_floor);
    CHECK(stored.floor <= std::max(seq, last_floor) + 1);
    last_floor = stored.floor;
    if (seq == 0) {
      CHECK(last_seq == 0);
      CHECK(node.version == 0);
      CHECK(node.active.empty());
      continue;
    }
    ++restarts_with_store;
    CHECK(seq >= last_seq);
    CHECK(node.version == seq);
    MarkerMap expected;
    REQUIRE(expected.init(kMarkers).ok());
    REQUIRE(
        node::markerMapFromUpload(
            test::makeUpload(kMarkers, seq % 2 == 1 ? 0 : 1, seq, static_cast<std::int32_t>(seq)), &expected)
            .accepted());
    CHECK(node.active == expected);
    CHECK(stored.map == expected);
    last_seq = seq;
  }
  INFO("kills " << kills << ", during the write " << kills_during_write << ", before ready "
                << kills_before_ready << ", last sequence " << last_seq);
  CHECK(kills_during_write >= kWantedDuringWrite);
  CHECK(restarts_with_store >= kills - 10);
  CHECK(last_seq >= 8);
}
