#include "io/xz_file.h"

#include <lzma.h>

#include <fstream>
#include <iterator>

#include "core/error.h"

namespace cylhon {
namespace {

std::string LzmaProblem(lzma_ret code) {
  switch (code) {
    case LZMA_FORMAT_ERROR:
      return "not xz data";
    case LZMA_DATA_ERROR:
      return "corrupt xz data";
    case LZMA_BUF_ERROR:
      return "truncated xz data";
    case LZMA_MEM_ERROR:
    case LZMA_MEMLIMIT_ERROR:
      return "out of memory decompressing";
    case LZMA_OPTIONS_ERROR:
      return "unsupported xz options";
    default:
      return "xz error " + std::to_string(static_cast<int>(code));
  }
}

}  // namespace

bool IsXzPath(const std::string& path) {
  return path.size() > 3 && path.compare(path.size() - 3, 3, ".xz") == 0;
}

std::string ReadXzFile(const std::string& path, size_t max_bytes) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot open");
  const std::string compressed((std::istreambuf_iterator<char>(file)),
                               std::istreambuf_iterator<char>());
  if (file.bad()) throw Error(path + ": cannot read");

  lzma_stream stream = LZMA_STREAM_INIT;
  // LZMA_CONCATENATED: `xz` may write several streams; all of them are the file.
  lzma_ret code = lzma_stream_decoder(&stream, UINT64_MAX, LZMA_CONCATENATED);
  if (code != LZMA_OK) throw Error(path + ": " + LzmaProblem(code));
  std::string out;
  char buffer[1 << 16];
  stream.next_in = reinterpret_cast<const uint8_t*>(compressed.data());
  stream.avail_in = compressed.size();
  lzma_action action = LZMA_FINISH;  // the whole input is there
  do {
    stream.next_out = reinterpret_cast<uint8_t*>(buffer);
    stream.avail_out = sizeof(buffer);
    code = lzma_code(&stream, action);
    out.append(buffer, sizeof(buffer) - stream.avail_out);
    if (out.size() > max_bytes) {
      lzma_end(&stream);
      throw Error(path + ": decompresses to more than " + std::to_string(max_bytes) + " bytes");
    }
  } while (code == LZMA_OK);
  lzma_end(&stream);
  if (code != LZMA_STREAM_END) throw Error(path + ": " + LzmaProblem(code));
  return out;
}

}  // namespace cylhon
