// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "tools/common/cli/subcommand.hpp"

namespace fidpose::tools {

/// `fidpose monitor [--url URL] [--prefix P] [--scene SCENE] [--frames N] [--timeout S] [--quiet]`:
/// prints a live node's poses and health from LCM and, at the end, a summary (with the scene's truth,
/// the accuracy).
const Subcommand& monitorSubcommand();

}  // namespace fidpose::tools
