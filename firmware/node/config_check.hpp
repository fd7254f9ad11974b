// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "firmware/node/node_config.hpp"

namespace fidpose::node {

/// What --check-config found in the files a parsed config names.
struct ConfigFilesCheck {
  std::vector<std::string> errors;  ///< one line each, naming the config key, the file, its line and field
  std::vector<std::string> notes;   ///< what was checked or would happen at start ("... would create it")
  [[nodiscard]] bool ok() const { return errors.empty(); }
};

/// Opens and checks every file `config` names, as the node reads them at start, without changing anything:
/// the calibration (parsed and validated, its distortion invertible over the image, at the size the v4l2 or
/// libcamera section requests), map.initial (parsed, at map.max_markers), map.key and map.next_key (read
/// and checked: a regular file, owner, mode, format; credential:NAME resolved), and the map store's folder
/// (exists and writable, or creatable: never created here). Every problem is listed, not only the first.
/// Init-time use (allocates).
ConfigFilesCheck checkConfigFiles(const NodeConfig& config);

}  // namespace fidpose::node
