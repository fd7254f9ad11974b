// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "tools/common/cli/subcommand.hpp"

namespace fidpose::tools {

/// `fidpose demo`: detection and overlays on the shared photographs and on a rendered scene, with a
/// short summary against the known truth.
const Subcommand& demoSubcommand();

}  // namespace fidpose::tools
