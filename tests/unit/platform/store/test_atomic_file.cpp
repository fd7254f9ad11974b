// SPDX-License-Identifier: Apache-2.0
// Atomic file replacement: the new bytes in place, the old file kept and the temporary file removed on
// every failure, which is named by its step and errno.
#include <catch2/catch.hpp>

#include <csignal>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "platform/store/atomic_file.hpp"

using namespace fidpose::platform;

namespace {

std::string testDir() {
  const std::string dir = "/tmp/fidpose_store_test_" + std::to_string(::getpid());
  ::mkdir(dir.c_str(), 0700);
  return dir;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool exists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}

std::span<const std::uint8_t> bytesOf(const std::string& text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

}  // namespace

TEST_CASE("a file is created and then replaced whole", "[platform_store]") {
  const std::string path = testDir() + "/created.store";
  std::remove(path.c_str());
  REQUIRE(replaceFileAtomically(path, bytesOf("first contents\n")).ok());
  CHECK(readAll(path) == "first contents\n");
  const std::string big(300000, 'x');
  REQUIRE(replaceFileAtomically(path, bytesOf(big)).ok());
  CHECK(readAll(path) == big);
  CHECK_FALSE(exists(temporaryPathFor(path)));
  struct stat info {};
  REQUIRE(::stat(path.c_str(), &info) == 0);
  CHECK((info.st_mode & 0777) == 0600);
  REQUIRE(replaceFileAtomically(path, {}).ok());
  CHECK(readAll(path).empty());
}

TEST_CASE("a temporary file left by a crash is overwritten", "[platform_store]") {
  const std::string path = testDir() + "/leftover.store";
  std::ofstream(temporaryPathFor(path)) << "half written garbage that is longer than the new contents";
  REQUIRE(replaceFileAtomically(path, bytesOf("new")).ok());
  CHECK(readAll(path) == "new");
  CHECK_FALSE(exists(temporaryPathFor(path)));
}

TEST_CASE("failures keep the old file and name the step and errno", "[platform_store]") {
  const std::string dir = testDir();
  SECTION("missing directory") {
    const FileWriteResult r = replaceFileAtomically(dir + "/no/such/dir/x.store", bytesOf("a"));
    CHECK(r.failed_step == FileStep::kOpenTemp);
    CHECK(r.error_number == ENOENT);
    CHECK(r.describe(dir + "/no/such/dir/x.store").find("ENOENT") != std::string::npos);
  }
  SECTION("the destination is a non-empty directory") {
    const std::string path = dir + "/is_a_dir";
    ::mkdir(path.c_str(), 0700);
    std::ofstream(path + "/inside") << "keep";
    const FileWriteResult r = replaceFileAtomically(path, bytesOf("a"));
    CHECK(r.failed_step == FileStep::kRename);
    CHECK(r.error_number != 0);
    CHECK(readAll(path + "/inside") == "keep");
    CHECK_FALSE(exists(temporaryPathFor(path)));
  }
  SECTION("the temporary path is taken by a directory") {
    const std::string path = dir + "/blocked.store";
    REQUIRE(replaceFileAtomically(path, bytesOf("old")).ok());
    ::mkdir(temporaryPathFor(path).c_str(), 0700);
    const FileWriteResult r = replaceFileAtomically(path, bytesOf("new"));
    CHECK(r.failed_step == FileStep::kOpenTemp);
    CHECK(r.error_number == EISDIR);
    CHECK(readAll(path) == "old");
    ::rmdir(temporaryPathFor(path).c_str());
  }
  SECTION("a write that runs out of room") {
    const std::string path = dir + "/full.store";
    REQUIRE(replaceFileAtomically(path, bytesOf("old")).ok());
    // A file size limit makes write() fail with EFBIG, as a full disk fails with ENOSPC.
    struct rlimit saved {};
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &saved) == 0);
    const auto previous = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit small = saved;
    small.rlim_cur = 4096;
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
    const FileWriteResult r = replaceFileAtomically(path, bytesOf(std::string(100000, 'n')));
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previous);
    CHECK(r.failed_step == FileStep::kWrite);
    CHECK(r.error_number == EFBIG);
    CHECK(r.describe(path).find("EFBIG") != std::string::npos);
    CHECK(r.describe(path).find(temporaryPathFor(path)) != std::string::npos);
    CHECK(readAll(path) == "old");
    CHECK_FALSE(exists(temporaryPathFor(path)));
  }
  SECTION("an empty path") { CHECK(replaceFileAtomically("", bytesOf("a")).failed_step == FileStep::kPath); }
}

TEST_CASE("a file in the current directory is replaced", "[platform_store]") {
  const std::string dir = testDir();
  char saved[4096];
  REQUIRE(::getcwd(saved, sizeof(saved)) != nullptr);
  REQUIRE(::chdir(dir.c_str()) == 0);
  const FileWriteResult r = replaceFileAtomically("relative.store", bytesOf("here"));
  REQUIRE(::chdir(saved) == 0);
  CHECK(r.ok());
  CHECK(readAll(dir + "/relative.store") == "here");
}

TEST_CASE("a file is read back whole through the seam, within its limit", "[platform_store]") {
  StoreSyscalls& sys = realStoreSyscalls();
  const std::string path = testDir() + "/read.store";
  const std::string big(200000, 'r');  // more than one read() chunk
  REQUIRE(replaceFileAtomically(sys, path, bytesOf(big)).ok());
  std::string bytes = "stale";
  CHECK(readFileBytes(sys, path, big.size(), &bytes).ok());
  CHECK(bytes == big);
  CHECK(readFileBytes(sys, path, big.size() - 1, &bytes).error_number == EFBIG);
  CHECK(bytes.empty());
  CHECK(readFileBytes(sys, path + ".none", 100, &bytes).error_number == ENOENT);
  CHECK(readFileBytes(sys, testDir(), 100, &bytes).error_number == EISDIR);

  REQUIRE(removeFileDurably(sys, path).ok());
  CHECK_FALSE(exists(path));
  CHECK(removeFileDurably(sys, path).ok());  // already gone
  CHECK(directoryOf(path) == testDir());
  CHECK(directoryOf("x.store") == ".");
  CHECK(directoryOf("/x.store") == "/");
}
