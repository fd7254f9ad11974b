// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "tools/common/cli/subcommand.hpp"

namespace fidpose::tools {

/// `fidpose eval`: the metrology report of a pipeline's poses of a rendered sequence against its truth.
const Subcommand& evalSubcommand();

}  // namespace fidpose::tools
