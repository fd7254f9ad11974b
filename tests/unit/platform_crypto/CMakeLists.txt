# SPDX-License-Identifier: Apache-2.0
if(FIDPOSE_CORE_ONLY)
  return()
endif()
fidpose_add_test(NAME test_platform_crypto HOST
  SOURCES test_hmac_sha256.cpp test_key_file.cpp test_map_upload_signature.cpp
  LIBS fidpose::platform_crypto)
# The atomic store has no test folder of its own; its tests sit with the crypto ones.
fidpose_add_test(NAME test_platform_store HOST SOURCES test_atomic_file.cpp LIBS fidpose::platform_store)
