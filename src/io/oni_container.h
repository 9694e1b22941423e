// The ONI container (OpenNI "NI10" files) and its depth codecs, in plain C++ with no OpenNI types:
// used by WriteOni, by ReadOni to validate a file before OpenNI2 sees it, and by fuzz targets.
// Layout facts: docs/ONI-FORMAT.md (OpenNI2 Source/Core/OniRecorder.cpp, Drivers/OniFile/).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace cylhon {
namespace oni {

constexpr uint32_t kRecordMagic = 0x0052494E;  // "NIR\0"
constexpr size_t kFileHeaderSize = 24;
constexpr size_t kRecordHeaderSize = 28;

/// \brief Record types of file version 1.0.1.0.
enum class RecordType : uint32_t {
  kIntProperty = 0x03,
  kRealProperty = 0x04,
  kStringProperty = 0x05,
  kGeneralProperty = 0x06,
  kNodeRemoved = 0x07,
  kDataBegin = 0x08,
  kStateReady = 0x09,
  kNewData = 0x0A,
  kEnd = 0x0B,
  kNodeAdded = 0x0D,
  kSeekTable = 0x0E,
};

/// \brief OpenNI production node types used here.
enum class NodeType : uint32_t { kDepth = 2, kImage = 3 };

/// \brief Little-endian FourCC of a 4-character codec name ("16zT", "NONE", "JPEG").
constexpr uint32_t FourCC(const char (&s)[5]) {
  return uint32_t(uint8_t(s[0])) | uint32_t(uint8_t(s[1])) << 8 | uint32_t(uint8_t(s[2])) << 16 |
         uint32_t(uint8_t(s[3])) << 24;
}
constexpr uint32_t kCodecNone = FourCC("NONE");
constexpr uint32_t kCodec16zT = FourCC("16zT");
constexpr uint32_t kCodec16zP = FourCC("16zP");  // plain 16z of the raw values
constexpr uint32_t kCodecJpeg = FourCC("JPEG");
/// \brief "16zT" style printable name of a FourCC (non-printable bytes as '?').
std::string CodecName(uint32_t fourcc);

/// \brief Where one NewData record's payload lies in the file.
struct FrameRecord {
  uint64_t timestamp_us = 0;
  uint32_t frame_id = 0;       // 1-based
  uint64_t record_offset = 0;  // position of the record header
  uint64_t payload_offset = 0;
  uint32_t payload_size = 0;
};

/// \brief One node (stream) of a parsed container.
struct ContainerNode {
  uint32_t id = 0;
  std::string name;
  uint32_t node_type = 0;    // NodeType
  uint32_t codec = 0;        // FourCC
  uint32_t frame_count = 0;  // as the (rewritten) NodeAdded record says
  uint64_t max_timestamp_us = 0;
  uint64_t seek_table_offset = 0;
  std::map<std::string, uint64_t> int_properties;
  std::map<std::string, double> real_properties;
  std::map<std::string, std::string> general_properties;  // raw bytes (also string properties)
  std::vector<FrameRecord> frames;                        // NewData records in file order

  /// \brief Width/height/fps from xnMapOutputMode; false when absent or malformed.
  bool MapOutputMode(int* width, int* height, int* fps) const;
};

/// \brief A parsed container: header fields and nodes in the order they were added.
struct Container {
  uint64_t global_max_timestamp = 0;
  uint32_t max_node_id = 0;
  bool has_end_record = false;
  std::vector<ContainerNode> nodes;

  /// \brief The first node of the given type, or nullptr.
  const ContainerNode* FindNode(NodeType type) const;
};

/// \brief Parses every record header of an ONI file held in `bytes` (nothing is decoded). Throws
/// cylhon::Error("<name>: ...") for a wrong magic/version, a record header or payload running past
/// the end of the file, a bad record magic, a malformed record body, or a NewData for an unknown
/// node.
Container ParseContainer(const std::string& bytes, const std::string& name);
/// \brief Same, reading from a seekable stream of `size` bytes (record bodies only; payloads
/// skipped).
Container ParseContainer(std::istream& in, uint64_t size, const std::string& name);

/// \brief Checks what ReadOni needs: a depth node with a 640x480-like map output mode, a known
/// depth codec, frame count > 0, and every depth payload decoding to exactly width*height values.
/// `in` is re-read for the payloads. Throws cylhon::Error("<name>: ...").
void ValidateDepthStream(const Container& container, std::istream& in, const std::string& name);

// ---- codecs
// ----------------------------------------------------------------------------------------

/// \brief OpenNI's 16z: first value raw u16, then nibble/byte-coded differences (byte-exact with
/// XnStreamCompressDepth16Z).
std::vector<uint8_t> Encode16z(const uint16_t* values, size_t count);
/// \brief 16z with an embedded table ("16zT", XnStreamCompressDepth16ZWithEmbTable): u16 N, N
/// sorted distinct values, then 16z of table indices. All values must be < max_value.
std::vector<uint8_t> Encode16zT(const uint16_t* values, size_t count, uint16_t max_value);

/// \brief Decodes 16z into `out` (at most `max_count` values). Returns false and sets `what` when
/// the stream is malformed or would produce more than `max_count` values.
bool Decode16z(const uint8_t* data, size_t size, size_t max_count, std::vector<uint16_t>* out,
               std::string* what);
/// \brief Decodes 16zT (table indices are range-checked).
bool Decode16zT(const uint8_t* data, size_t size, size_t max_count, std::vector<uint16_t>* out,
                std::string* what);

// ---- writing
// ---------------------------------------------------------------------------------------

/// \brief Emits records the way OpenNI2's Recorder does, into a seekable stream (an ofstream or an
/// ostringstream). Usage: AddNode + properties per node, BeginData, AddFrame..., Finish.
class ContainerWriter {
 public:
  /// \brief Writes the 24-byte file header (max node id patched in Finish).
  explicit ContainerWriter(std::ostream& out);

  /// \brief NodeAdded (placeholder, rewritten in Finish); returns the node id (1, 2, ...).
  uint32_t AddNode(const std::string& name, NodeType type, uint32_t codec);
  void AddInt(uint32_t node, const std::string& name, uint64_t value);
  void AddReal(uint32_t node, const std::string& name, double value);
  void AddGeneral(uint32_t node, const std::string& name, const void* data, size_t size);
  /// \brief StateReady + DataBegin for every node.
  void BeginData();
  /// \brief One NewData record (frame ids count from 1 per node).
  void AddFrame(uint32_t node, uint64_t timestamp_us, const void* payload, size_t size);
  /// \brief NodeRemoved + SeekTable per node, End, then rewrites NodeAdded records and the header.
  void Finish();

 private:
  struct NodeState {
    std::string name;
    uint32_t type = 0;
    uint32_t codec = 0;
    uint64_t node_added_offset = 0;
    uint64_t last_new_data_offset = 0;
    uint64_t last_timestamp = 0;
    std::map<std::string, uint64_t> last_property_offset;
    struct Entry {
      uint64_t timestamp;
      uint64_t offset;
    };
    std::vector<Entry> seek_entries;
  };
  uint64_t Tell() const;
  void WriteRecord(uint32_t type, uint32_t node, const std::string& fields, const void* payload,
                   size_t payload_size, uint64_t undo);
  void WriteNodeAdded(uint32_t node, uint32_t frame_count, uint64_t max_ts, uint64_t seek_pos);
  uint64_t PropertyUndo(uint32_t node, const std::string& name);

  std::ostream& out_;
  std::vector<NodeState> nodes_;
  bool finished_ = false;
};

}  // namespace oni
}  // namespace cylhon
