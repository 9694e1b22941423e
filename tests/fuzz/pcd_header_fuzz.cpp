// libFuzzer target: ReadOrganizedPcd (io/pcd.h: header checks, then pcl::PCDReader) on arbitrary
// bytes written to a temporary file. Any input must read or throw cylhon::Error.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_temp_file.h"
#include "io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cylhon::fuzz::WriteTempFile("pcd", ".pcd", data, size);
  for (bool organized : {true, false}) {
    cylhon::PcdReadOptions options;
    options.require_organized = organized;
    options.allow_all_nan = !organized;
    try {
      const cylhon::OrganizedCloud cloud = cylhon::ReadOrganizedPcd(path, options);
      if (cloud.points_in_camera.size() != cloud.size()) __builtin_trap();
      if (!cloud.rgb.empty() && cloud.rgb.size() != 3 * cloud.size()) __builtin_trap();
    } catch (const cylhon::Error&) {
    }
  }
  return 0;
}
