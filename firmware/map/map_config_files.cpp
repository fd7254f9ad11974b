// SPDX-License-Identifier: Apache-2.0
#include "firmware/map/map_config_files.hpp"

#include <cerrno>
#include <cstring>

#include <sys/stat.h>
#include <unistd.h>

#include "firmware/map/map_manager.hpp"
#include "map/map_yaml.hpp"
#include "platform/crypto/map_keys.hpp"
#include "platform/files/text_file.hpp"
#include "platform/store/atomic_file.hpp"

namespace fidpose::node {
namespace {

std::string errnoText(int error_number) {
  const char* name = strerrorname_np(error_number);
  std::string text = name != nullptr ? std::string(name) : "errno " + std::to_string(error_number);
  return text + " (" + std::strerror(error_number) + ")";
}

/// The parent folder of `dir` ("" when it has none: "/" or a bare name).
std::string parentOf(const std::string& dir) {
  std::string d = dir;
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  const std::size_t slash = d.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return d == "/" ? std::string() : "/";
  return d.substr(0, slash);
}

}  // namespace

Status loadMapFile(const std::string& path, MarkerMap* map, MarkerMap* scratch, std::string* error) {
  std::string text;
  std::string read_error;
  if (!platform::readTextFile(path, &text, &read_error)) {
    *error = "map.initial: " + read_error;
    return Status::failure(StatusCode::kIoError, "initial map cannot be read");
  }
  const ParseError parsed = parseMarkerMap(text, map, scratch);
  if (!parsed.ok()) {
    *error = "map.initial: '" + path + "': " + parsed.message;
    return Status::failure(parsed.code, "initial map does not read");
  }
  return Status::success();
}

Status checkMapKeyFiles(const MapManagerConfig& config, int* keys_read, std::string* error) {
  platform::MapKeyRing keys;
  if (keys_read != nullptr) *keys_read = 0;
  std::string why;
  if (!config.key_path.empty()) {
    const Status s = keys.load(config.key_id, config.key_path, &why);
    if (!s.ok()) {
      *error = "map.key: " + why;
      return s;
    }
  }
  if (!config.next_key_path.empty()) {
    const Status s = keys.load(config.next_key_id, config.next_key_path, &why);
    if (!s.ok()) {
      *error = "map.next_key: " + why;
      return s;
    }
  }
  if (keys_read != nullptr) *keys_read = static_cast<int>(keys.size());
  return Status::success();
}

Status prepareStoreFolder(const std::string& store_path, bool create, std::string* note, std::string* error) {
  const std::string dir = platform::directoryOf(store_path);
  const std::string where = "map.store: folder '" + dir + "'";
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) {
      *error = where + " is not a folder";
      return Status::failure(StatusCode::kInvalidArgument, "the store's folder is not a folder");
    }
    if (::access(dir.c_str(), W_OK | X_OK) != 0) {
      *error = where + " is not writable: " + errnoText(errno);
      return Status::failure(StatusCode::kIoError, "the store's folder is not writable");
    }
    return Status::success();
  }
  if (errno != ENOENT) {
    *error = where + " cannot be used: " + errnoText(errno);
    return Status::failure(StatusCode::kIoError, "the store's folder cannot be examined");
  }
  // Missing: the nearest existing parent decides whether it can be made.
  std::string parent = parentOf(dir);
  while (!parent.empty() && ::stat(parent.c_str(), &st) != 0) {
    if (errno != ENOENT) {
      *error = where + " cannot be created: '" + parent + "': " + errnoText(errno);
      return Status::failure(StatusCode::kIoError, "the store's folder cannot be created");
    }
    parent = parentOf(parent);
  }
  if (parent.empty() || !S_ISDIR(st.st_mode) || ::access(parent.c_str(), W_OK | X_OK) != 0) {
    const int e = parent.empty() ? ENOENT : !S_ISDIR(st.st_mode) ? ENOTDIR : errno;
    *error = where + " is missing and cannot be created (in '" + parent + "'): " + errnoText(e);
    return Status::failure(StatusCode::kIoError, "the store's folder cannot be created");
  }
  if (!create) {
    *note = where + " is missing and can be created";
    return Status::success();
  }
  // Every missing level, from the top down.
  const std::size_t first = parent == "." ? 1 : parent.size() + 1;
  for (std::size_t at = dir.find('/', first);; at = dir.find('/', at + 1)) {
    const std::string level = at == std::string::npos ? dir : dir.substr(0, at);
    if (!level.empty() && ::mkdir(level.c_str(), 0700) != 0 && errno != EEXIST) {
      *error = where + " cannot be created: mkdir '" + level + "': " + errnoText(errno);
      return Status::failure(StatusCode::kIoError, "the store's folder cannot be created");
    }
    if (at == std::string::npos) break;
  }
  *note = where + " was missing: created";
  return Status::success();
}

}  // namespace fidpose::node
