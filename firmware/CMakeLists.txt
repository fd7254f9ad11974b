# SPDX-License-Identifier: Apache-2.0
# The onboard program fidpose-node (composition root, config, main loop, map manager) is built here.
# It links only the core, the platform adapters, LCM and what the kernel gives; see firmware/README.md.
# The map manager first: the node links it.
add_subdirectory(map)
add_subdirectory(node)
