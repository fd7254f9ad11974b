# SPDX-License-Identifier: Apache-2.0
# Turns a text file into a C++ source defining `std::string_view <FUNCTION>()` that returns its bytes.
# cmake -DINPUT=file -DOUTPUT=file.cpp -DFUNCTION=qualified::name -DHEADER=header.hpp -P embed_text.cmake
file(READ ${INPUT} hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR byte_count "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "(0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],0x[0-9a-f][0-9a-f],)" "\\1\n" bytes "${bytes}")
get_filename_component(input_name ${INPUT} NAME)
string(REGEX REPLACE "::[^:]*$" "" ns "${FUNCTION}")
string(REGEX REPLACE "^.*::" "" fn "${FUNCTION}")
file(WRITE ${OUTPUT} "// Generated at build time from ${input_name} by embed_text.cmake; edit the source file instead.\n"
  "#include \"${HEADER}\"\n\n"
  "namespace ${ns} {\nnamespace {\nconstexpr unsigned char kBytes[] = {\n${bytes}0x00};\n}  // namespace\n\n"
  "std::string_view ${fn}() {\n"
  "  return std::string_view(reinterpret_cast<const char*>(kBytes), ${byte_count});\n}\n\n"
  "}  // namespace ${ns}\n")
