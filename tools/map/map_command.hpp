// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "tools/common/cli/subcommand.hpp"

namespace fidpose::tools {

/// `fidpose map upload MAP --key KEY ...`: signs a marker map, sends it to a node over LCM and waits for
/// the node's ack.
const Subcommand& mapSubcommand();

}  // namespace fidpose::tools
