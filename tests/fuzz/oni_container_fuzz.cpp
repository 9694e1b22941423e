// libFuzzer target: the ONI container parser and depth validation (io/oni_container.h), the code
// ReadOni runs on a file before OpenNI2 sees it. Any input must parse or throw cylhon::Error.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/error.h"
#include "io/oni_container.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const cylhon::oni::Container container = cylhon::oni::ParseContainer(bytes, "fuzz.oni");
    std::istringstream in(bytes);
    cylhon::oni::ValidateDepthStream(container, in, "fuzz.oni");
    for (const cylhon::oni::ContainerNode& node : container.nodes) {
      int width = 0, height = 0, fps = 0;
      node.MapOutputMode(&width, &height, &fps);
      (void)cylhon::oni::CodecName(node.codec);
    }
  } catch (const cylhon::Error&) {
  }
  return 0;
}
