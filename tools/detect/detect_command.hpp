// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "tools/common/cli/subcommand.hpp"

namespace fidpose::tools {

/// `fidpose detect`: markers in images, folders of images and videos; JSON lines or a summary, overlays.
const Subcommand& detectSubcommand();

}  // namespace fidpose::tools
