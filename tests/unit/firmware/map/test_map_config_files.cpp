// SPDX-License-Identifier: Apache-2.0
// The files a node config names, read and checked as the node's start and --check-config do: the initial
// map (its errors name map.initial, the file, the field and the line, or the errno), the key files
// (map.key, map.next_key; a FIFO refused at once) and the store's folder (made at start by a bench, only
// looked at by a check).
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "firmware/map/map_config_files.hpp"
#include "firmware/map/map_manager.hpp"
#include "upload_fixture.hpp"

namespace fidpose::node {
namespace {

namespace fs = std::filesystem;

/// A key file of 32 bytes, mode 0600, at `path`.
void writeKeyFile(const std::string& path) {
  std::ofstream(path) << "# key\n" << std::string(64, 'a') << "\n";
  ::chmod(path.c_str(), 0600);
}

TEST_CASE("initial map bad or missing: the error names map.initial, the file, the field and the line",
          "[firmware_map][config_files]") {
  const std::string dir = test::makeTempDir("config_files_map");
  MarkerMap map, scratch;
  REQUIRE(map.init(16).ok());
  REQUIRE(scratch.init(16).ok());
  std::string error;
  SECTION("a bad key in a marker") {
    std::ofstream(dir + "/bad.yaml")
        << "fidpose_map: 1\nname: x\nversion: 1\nmarkers:\n"
           "  - {id: 0, dictionary: DICT_6X6_250, side_m: 0.05, t_m: [0, 0, 0],\n"
           "     q_wxyz: [1, 0, 0, 0], colour: red}\n";
    CHECK_FALSE(loadMapFile(dir + "/bad.yaml", &map, &scratch, &error).ok());
    INFO(error);
    CHECK(error.find("map.initial: '" + dir + "/bad.yaml': markers[0]") == 0);
    CHECK(error.find("colour") != std::string::npos);
    CHECK(error.find("(line 6, column") != std::string::npos);
  }
  SECTION("a missing file names the errno reason") {
    CHECK(loadMapFile(dir + "/none.yaml", &map, &scratch, &error).code == StatusCode::kIoError);
    CHECK(error == "map.initial: cannot open '" + dir + "/none.yaml': No such file or directory");
  }
  SECTION("a FIFO is refused at once") {
    REQUIRE(::mkfifo((dir + "/fifo").c_str(), 0600) == 0);
    CHECK_FALSE(loadMapFile(dir + "/fifo", &map, &scratch, &error).ok());
    CHECK(error == "map.initial: '" + dir + "/fifo' is not a regular file (it is a FIFO)");
  }
  SECTION("the map manager's start gives the same line") {
    test::TestNode node(dir);
    node.config.initial_map_path = dir + "/none.yaml";
    CHECK_FALSE(node.init().ok());
    CHECK(std::string(node.manager.lastError()) ==
          "map.initial: cannot open '" + dir + "/none.yaml': No such file or directory");
  }
}

TEST_CASE("key files named by the config are read as the node reads them, a FIFO refused at once",
          "[firmware_map][config_files]") {
  const std::string dir = test::makeTempDir("config_files_keys");
  MapManagerConfig config;
  std::string error;
  int keys = -1;
  CHECK(checkMapKeyFiles(config, &keys, &error).ok());
  CHECK(keys == 0);
  writeKeyFile(dir + "/k.hex");
  config.key_path = dir + "/k.hex";
  CHECK(checkMapKeyFiles(config, &keys, &error).ok());
  CHECK(keys == 1);
  SECTION("a FIFO as the next key") {
    REQUIRE(::mkfifo((dir + "/fifo").c_str(), 0600) == 0);
    config.next_key_path = dir + "/fifo";
    CHECK_FALSE(checkMapKeyFiles(config, &keys, &error).ok());
    CHECK(error == "map.next_key: key file: '" + dir + "/fifo' is not a regular file (it is a FIFO)");
  }
  SECTION("a key open to others") {
    ::chmod((dir + "/k.hex").c_str(), 0644);
    CHECK_FALSE(checkMapKeyFiles(config, &keys, &error).ok());
    CHECK(error.find("map.key: key file '" + dir + "/k.hex': permissions 0644 are too open") == 0);
  }
}

TEST_CASE("the store folder: created with its parents at a bench's start, only looked at by a check",
          "[firmware_map][config_files]") {
  const std::string dir = test::makeTempDir("config_files_store");
  std::string note, error;
  SECTION("missing: a check says it can be created and creates nothing") {
    CHECK(prepareStoreFolder(dir + "/a/b/map.store", false, &note, &error).ok());
    CHECK(note == "map.store: folder '" + dir + "/a/b' is missing and can be created");
    CHECK_FALSE(fs::exists(dir + "/a"));
  }
  SECTION("missing: created, every level") {
    CHECK(prepareStoreFolder(dir + "/a/b/map.store", true, &note, &error).ok());
    CHECK(note == "map.store: folder '" + dir + "/a/b' was missing: created");
    CHECK(fs::is_directory(dir + "/a/b"));
    note.clear();
    CHECK(prepareStoreFolder(dir + "/a/b/map.store", true, &note, &error).ok());
    CHECK(note.empty());
  }
  SECTION("a file in the way names the path and the errno") {
    std::ofstream(dir + "/file") << "x";
    CHECK_FALSE(prepareStoreFolder(dir + "/file/b/map.store", false, &note, &error).ok());
    CHECK(error == "map.store: folder '" + dir + "/file/b' cannot be used: ENOTDIR (Not a directory)");
    CHECK_FALSE(prepareStoreFolder(dir + "/file/map.store", true, &note, &error).ok());
    CHECK(error == "map.store: folder '" + dir + "/file' is not a folder");
  }
  SECTION("the map manager of a bench (store_provision auto) makes a nested folder at start") {
    test::TestNode node(dir);
    node.config.store_path = dir + "/state/deeper/map.store";
    node.config.store_provision_auto = true;
    REQUIRE(node.init().ok());
    CHECK(fs::exists(dir + "/state/deeper/map.store.a"));
    CHECK(std::string(node.manager.warning())
              .find("map.store: folder '" + dir + "/state/deeper' was missing: created") !=
          std::string::npos);
  }
}

}  // namespace
}  // namespace fidpose::node
