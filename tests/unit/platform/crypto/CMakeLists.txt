# SPDX-License-Identifier: Apache-2.0
if(FIDPOSE_CORE_ONLY)
  return()
endif()
fidpose_add_test(NAME test_platform_crypto HOST
  SOURCES test_hmac_sha256.cpp test_key_file.cpp test_map_upload_signature.cpp
  LIBS fidpose::platform_crypto)
