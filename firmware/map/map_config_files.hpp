// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "core/status.hpp"
#include "map/marker_map.hpp"

namespace fidpose::node {

struct MapManagerConfig;

/// Reads the map file `path` (map.initial) into `map` (init()ed; `scratch` of the same capacity is the
/// parser's spare map). On failure `error` is one line naming the config key, the file and the parser's
/// field and line ("map.initial: 'board.yaml': markers[2].side_m: ... (line 12, column 13)") or the file's
/// own error with its errno reason ("map.initial: cannot open 'board.yaml': No such file or directory").
/// Init-time use (allocates).
Status loadMapFile(const std::string& path, MarkerMap* map, MarkerMap* scratch, std::string* error);

/// Reads and checks the key files of `config` (map.key, map.next_key) as the node does at start
/// (platform::MapKeyRing::load: credential:NAME resolved, a regular file, owner, mode, format), keeping
/// nothing. On failure `error` names the config key and the file ("map.key: key file 'k.hex': ...").
/// `keys_read` (optional): how many were read.
Status checkMapKeyFiles(const MapManagerConfig& config, int* keys_read, std::string* error);

/// The map store's folder (the folder of `store_path`): it must exist and be writable by this process.
/// With `create`, a missing folder is created (with its missing parents, mode 0700) and `note` says so;
/// without, `note` says it is missing and can be created when its nearest existing parent is writable.
/// Failure (a parent not writable, a file in the way, an errno from mkdir): `error` names the folder and the
/// errno
/// ("map.store: folder '/var/lib/fidpose': cannot be created: EACCES (Permission denied)"). Init-time use.
Status prepareStoreFolder(const std::string& store_path, bool create, std::string* note, std::string* error);

}  // namespace fidpose::node
