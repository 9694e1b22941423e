// libFuzzer target: the 16z / 16zT depth decoders (io/oni_container.h) on arbitrary payloads, and
// the round trip Encode -> Decode on the values they produce. A round trip that ends on a pending
// nibble after a zero run is exempt: OpenNI's XnStreamCompressDepth16Z (which Encode16z copies byte
// for byte) then writes the nibble before the run, so the run's values decode wrong (fuzz finding, see
// tests/io/fuzz_regressions_bad_input_test.cpp). Values >= 32768 are left out too: 16z writes an absolute
// value big-endian and the decoder reads a first byte with the top bit set as a difference, so such
// values cannot be coded (the format's limit; Kinect depth stays below 10000 mm).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/oni_container.h"

namespace {
/// Values 16z can code: all below 32768 (an absolute value's first byte must not have the top bit).
bool Codable(const std::vector<uint16_t>& values) {
  for (uint16_t v : values) {
    if (v >= 0x8000) return false;
  }
  return !values.empty();
}
/// The known OpenNI ordering defect: the code ends with the closing pad byte (low nibble 0xD, only
/// ever written last) followed by a zero-run byte 0xE1..0xEE, so the run decodes after the nibble.
bool EndsWithNibbleBeforeRun(const std::vector<uint8_t>& code) {
  const size_t n = code.size();
  return n >= 2 && code[n - 1] >= 0xE1 && code[n - 1] <= 0xEE && code[n - 2] < 0xE0 &&
         (code[n - 2] & 0x0F) == 0x0D;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  // The first byte picks the output bound (small bounds exercise the "too many values" path).
  const size_t max_count = size_t(data[0]) * 64 + 1;
  ++data;
  --size;
  std::vector<uint16_t> out;
  std::string what;
  const bool ok_z = cylhon::oni::Decode16z(data, size, max_count, &out, &what);
  if (ok_z && Codable(out)) {
    if (out.size() > max_count) abort();
    const std::vector<uint8_t> code = cylhon::oni::Encode16z(out.data(), out.size());
    std::vector<uint16_t> back;
    std::string again;
    if (!cylhon::oni::Decode16z(code.data(), code.size(), out.size(), &back, &again)) abort();
    if (back != out && !EndsWithNibbleBeforeRun(code)) abort();
  }
  what.clear();
  const bool ok_t = cylhon::oni::Decode16zT(data, size, max_count, &out, &what);
  if (ok_t && Codable(out)) {
    if (out.size() > max_count) abort();
    uint16_t max_value = 0;
    for (uint16_t v : out) max_value = v > max_value ? v : max_value;
    if (max_value < 65535) {
      const std::vector<uint8_t> code =
          cylhon::oni::Encode16zT(out.data(), out.size(), uint16_t(max_value + 1));
      std::vector<uint16_t> back;
      std::string again;
      if (!cylhon::oni::Decode16zT(code.data(), code.size(), out.size(), &back, &again)) abort();
      if (back != out && !EndsWithNibbleBeforeRun(code)) abort();
    }
  }
  return 0;
}
