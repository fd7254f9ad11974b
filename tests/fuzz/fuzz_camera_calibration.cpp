// SPDX-License-Identifier: Apache-2.0
// The camera calibration reader (camera/calibration_text.hpp; platform/files/camera_calibration_file.cpp
// reads the file and calls it) on arbitrary text: never crashes, fails with a message, leaves the output
// unchanged on failure, and a calibration it accepts validates.
#include <cstring>

#include "camera/calibration_text.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fidpose;
  CameraCalibration out;
  out.camera_name[0] = 'x';
  const ParseError error = parseCameraCalibration(fuzz::asText(data, size), &out);
  const bool ok = error.code == StatusCode::kOk;
  FUZZ_CHECK(std::memchr(error.message, '\0', sizeof error.message) != nullptr);
  if (!ok) {
    FUZZ_CHECK(error.message[0] != '\0');
    FUZZ_CHECK(out.camera_name[0] == 'x' && out.camera.width() == 0);
  } else {
    FUZZ_CHECK(out.camera.validate().ok());
  }
  return 0;
}
