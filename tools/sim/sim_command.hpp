// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "tools/common/cli/subcommand.hpp"

namespace fidpose::tools {

/// `fidpose sim SCENE --out DIR`: renders a scene file's frames to PNG with their exact truth, the
/// pipeline's calibration file and each target's marker map.
const Subcommand& simSubcommand();

}  // namespace fidpose::tools
