# SPDX-License-Identifier: Apache-2.0
# HMAC-SHA256 and SHA-256 (OpenSSL's libcrypto), constant-time comparison and the pre-shared key file of
# map uploads. Host and node builds only.
if(FIDPOSE_CORE_ONLY)
  return()
endif()
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(fidpose_platform_crypto hmac_sha256.cpp key_file.cpp map_keys.cpp map_upload_signature.cpp)
add_library(fidpose::platform_crypto ALIAS fidpose_platform_crypto)
set_target_properties(fidpose_platform_crypto PROPERTIES EXPORT_NAME platform_crypto)
target_include_directories(fidpose_platform_crypto PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fidpose_platform_crypto PUBLIC fidpose::platform_lcm fidpose::base PRIVATE fidpose::platform_files OpenSSL::Crypto)
target_compile_options(fidpose_platform_crypto PRIVATE ${FIDPOSE_WARNINGS} $<$<BOOL:${FIDPOSE_WERROR}>:-Werror>)
