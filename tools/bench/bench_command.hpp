// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "tools/common/cli/subcommand.hpp"

namespace fidpose::tools {

/// `fidpose bench`: speed and accuracy of fidpose against OpenCV's and AprilTag's detectors on the same
/// rendered frames, in one run.
const Subcommand& benchSubcommand();

}  // namespace fidpose::tools
