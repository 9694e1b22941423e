// libFuzzer target: ReadCalibration (io/calibration_file.h, OpenCV FileStorage YAML) on arbitrary
// bytes written to a temporary .yml file. Any input must read or throw cylhon::Error.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_temp_file.h"
#include "io/calibration_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cylhon::fuzz::WriteTempFile("calib", ".yml", data, size);
  try {
    const cylhon::Calibration calibration = cylhon::ReadCalibration(path);
    cylhon::CheckKinectCount(calibration, 3, path);
  } catch (const cylhon::Error&) {
  }
  return 0;
}
