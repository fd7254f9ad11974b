// SPDX-License-Identifier: Apache-2.0
#include "platform/files/regular_file.hpp"
#include "platform/files/text_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "scratch_dir.hpp"

using fidpose::platform::readTextFile;

TEST_CASE("readTextFile reads whole files and names the path on failure", "[platform][files]") {
  const fidpose::test::ScratchDir dir;
  std::string text = "unchanged";
  std::string error;
  SECTION("a file, byte for byte") {
    const std::string content = std::string("a: 1\r\nb: \"x\"\n") + std::string(100000, 'z') + '\0' + "tail";
    std::ofstream(dir.file("f.txt"), std::ios::binary) << content;
    REQUIRE(readTextFile(dir.file("f.txt"), &text, &error));
    CHECK(text == content);
  }
  SECTION("an empty file") {
    std::ofstream(dir.file("empty.txt")).flush();
    REQUIRE(readTextFile(dir.file("empty.txt"), &text, &error));
    CHECK(text.empty());
  }
  SECTION("a missing file") {
    CHECK_FALSE(readTextFile(dir.file("none.yml"), &text, &error));
    CHECK(error == "cannot open '" + dir.file("none.yml") + "': No such file or directory");
    CHECK(text == "unchanged");
  }
  SECTION("a directory") {
    CHECK_FALSE(readTextFile(dir.file(""), &text, &error));
    CHECK(error.find("is not a regular file (it is a folder)") != std::string::npos);
  }
  SECTION("a FIFO is refused at once, not waited on") {
    REQUIRE(::mkfifo(dir.file("fifo").c_str(), 0600) == 0);
    CHECK_FALSE(readTextFile(dir.file("fifo"), &text, &error));
    CHECK(error == "'" + dir.file("fifo") + "' is not a regular file (it is a FIFO)");
    CHECK(text == "unchanged");
  }
  SECTION("a character device") {
    CHECK_FALSE(readTextFile("/dev/zero", &text, &error));
    CHECK(error == "'/dev/zero' is not a regular file (it is a character device)");
  }
  SECTION("a symbolic link loop") {
    REQUIRE(::symlink(dir.file("b").c_str(), dir.file("a").c_str()) == 0);
    REQUIRE(::symlink(dir.file("a").c_str(), dir.file("b").c_str()) == 0);
    CHECK_FALSE(readTextFile(dir.file("a"), &text, &error));
    CHECK(error == "cannot open '" + dir.file("a") + "': too many levels of symbolic links (a loop?)");
  }
  SECTION("a file over the size limit") {
    std::ofstream(dir.file("big.txt")) << std::string(2000, 'x');
    CHECK_FALSE(readTextFile(dir.file("big.txt"), &text, &error, 1000));
    CHECK(error.find("is larger than 1000 bytes") != std::string::npos);
    CHECK(readTextFile(dir.file("big.txt"), &text, &error, 2000));
  }
}

TEST_CASE("FIFOs: openRegularFile, the check of binary files such as keys, refuses one at once",
          "[platform][files]") {
  const fidpose::test::ScratchDir dir;
  std::string error;
  struct stat info {};
  SECTION("a regular file opens, with its stat") {
    std::ofstream(dir.file("k.hex")) << "abcd";
    const int fd = fidpose::platform::openRegularFile(dir.file("k.hex"), &info, &error);
    REQUIRE(fd >= 0);
    CHECK(info.st_size == 4);
    char bytes[8] = {};
    CHECK(::read(fd, bytes, sizeof bytes) == 4);
    ::close(fd);
  }
  SECTION("a FIFO without a writer") {
    REQUIRE(::mkfifo(dir.file("fifo").c_str(), 0600) == 0);
    CHECK(fidpose::platform::openRegularFile(dir.file("fifo"), &info, &error) == -1);
    CHECK(error == "'" + dir.file("fifo") + "' is not a regular file (it is a FIFO)");
  }
  SECTION("a missing file names the errno reason") {
    CHECK(fidpose::platform::openRegularFile(dir.file("none"), nullptr, &error) == -1);
    CHECK(error == "cannot open '" + dir.file("none") + "': No such file or directory");
  }
}
