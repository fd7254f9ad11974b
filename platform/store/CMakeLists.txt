# SPDX-License-Identifier: Apache-2.0
# Atomic file replacement (temporary file, fsync, rename, directory fsync) for state that must survive a
# crash whole: the node's accepted marker map.
add_library(fidpose_platform_store atomic_file.cpp store_syscalls.cpp)
add_library(fidpose::platform_store ALIAS fidpose_platform_store)
set_target_properties(fidpose_platform_store PROPERTIES EXPORT_NAME platform_store)
target_include_directories(fidpose_platform_store PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_options(fidpose_platform_store PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
