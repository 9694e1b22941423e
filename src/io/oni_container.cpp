#include "io/oni_container.h"

#include <algorithm>
#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>

#include "core/error.h"

namespace cylhon {
namespace oni {
namespace {

// ---- little-endian helpers ----
void PutU16(std::string* s, uint16_t v) {
  s->push_back(char(v & 0xFF));
  s->push_back(char(v >> 8));
}
void PutU32(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(char((v >> (8 * i)) & 0xFF));
}
void PutU64(std::string* s, uint64_t v) {
  for (int i = 0; i < 8; ++i) s->push_back(char((v >> (8 * i)) & 0xFF));
}
void PutString(std::string* s, const std::string& text) {  // u32 length incl. NUL, bytes, NUL
  PutU32(s, uint32_t(text.size() + 1));
  s->append(text);
  s->push_back('\0');
}
uint16_t GetU16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
uint32_t GetU32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint64_t GetU64(const uint8_t* p) { return uint64_t(GetU32(p)) | uint64_t(GetU32(p + 4)) << 32; }

std::string Hex(uint64_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

/// Sequential reader of one record body; every read is bounds-checked.
class BodyReader {
 public:
  BodyReader(const std::vector<uint8_t>& body, std::string where)
      : body_(body), where_(std::move(where)) {}
  const uint8_t* Take(size_t n, const char* what) {
    if (n > body_.size() - pos_) {
      throw Error(where_ + ": record body too short for " + what + " (needs " + std::to_string(n) +
                  " more bytes, has " + std::to_string(body_.size() - pos_) + ")");
    }
    const uint8_t* p = body_.data() + pos_;
    pos_ += n;
    return p;
  }
  uint32_t U32(const char* what) { return GetU32(Take(4, what)); }
  uint64_t U64(const char* what) { return GetU64(Take(8, what)); }
  std::string String(const char* what) {
    const uint32_t length = U32(what);
    if (length == 0)
      throw Error(where_ + ": empty " + std::string(what) + " string (length 0, expected >= 1)");
    const uint8_t* p = Take(length, what);
    if (p[length - 1] != 0)
      throw Error(where_ + ": " + std::string(what) + " string is not NUL-terminated");
    return std::string(reinterpret_cast<const char*>(p), length - 1);
  }

 private:
  const std::vector<uint8_t>& body_;
  std::string where_;
  size_t pos_ = 0;
};

bool ReadAt(std::istream& in, uint64_t offset, void* buffer, size_t n) {
  in.clear();
  in.seekg(std::streamoff(offset));
  if (!in) return false;
  in.read(static_cast<char*>(buffer), std::streamsize(n));
  return size_t(in.gcount()) == n;
}

const char* RecordName(uint32_t type) {
  switch (RecordType(type)) {
    case RecordType::kIntProperty:
      return "IntProperty";
    case RecordType::kRealProperty:
      return "RealProperty";
    case RecordType::kStringProperty:
      return "StringProperty";
    case RecordType::kGeneralProperty:
      return "GeneralProperty";
    case RecordType::kNodeRemoved:
      return "NodeRemoved";
    case RecordType::kDataBegin:
      return "DataBegin";
    case RecordType::kStateReady:
      return "StateReady";
    case RecordType::kNewData:
      return "NewData";
    case RecordType::kEnd:
      return "End";
    case RecordType::kNodeAdded:
      return "NodeAdded";
    case RecordType::kSeekTable:
      return "SeekTable";
  }
  return "unknown";
}

}  // namespace

std::string CodecName(uint32_t fourcc) {
  std::string name;
  for (int i = 0; i < 4; ++i) {
    const char c = char((fourcc >> (8 * i)) & 0xFF);
    name.push_back(c >= 32 && c < 127 ? c : '?');
  }
  return name;
}

bool ContainerNode::MapOutputMode(int* width, int* height, int* fps) const {
  const auto it = general_properties.find("xnMapOutputMode");
  if (it == general_properties.end() || it->second.size() != 12) return false;
  const auto* p = reinterpret_cast<const uint8_t*>(it->second.data());
  *width = int(GetU32(p));
  *height = int(GetU32(p + 4));
  *fps = int(GetU32(p + 8));
  return true;
}

const ContainerNode* Container::FindNode(NodeType type) const {
  for (const ContainerNode& node : nodes) {
    if (node.node_type == uint32_t(type)) return &node;
  }
  return nullptr;
}

Container ParseContainer(const std::string& bytes, const std::string& name) {
  std::istringstream in(bytes);
  return ParseContainer(in, bytes.size(), name);
}

Container ParseContainer(std::istream& in, uint64_t size, const std::string& name) {
  Container container;
  uint8_t header[kFileHeaderSize];
  if (size < kFileHeaderSize || !ReadAt(in, 0, header, kFileHeaderSize)) {
    throw Error(name + ": not an ONI file (" + std::to_string(size) +
                " bytes, shorter than the 24-byte header)");
  }
  if (std::memcmp(header, "NI10", 4) != 0) {
    throw Error(name + ": not an ONI file (wrong magic, expected \"NI10\")");
  }
  const unsigned major = header[4], minor = header[5], maintenance = GetU16(header + 6);
  const uint32_t build = GetU32(header + 8);
  if (major != 1 || minor != 0 || maintenance != 1 || build != 0) {
    throw Error(name + ": unsupported ONI version " + std::to_string(major) + "." +
                std::to_string(minor) + "." + std::to_string(maintenance) + "." +
                std::to_string(build) + " (expected 1.0.1.0)");
  }
  container.global_max_timestamp = GetU64(header + 12);
  container.max_node_id = GetU32(header + 20);

  auto find_node = [&](uint32_t id) -> ContainerNode* {
    for (ContainerNode& node : container.nodes) {
      if (node.id == id) return &node;
    }
    return nullptr;
  };

  uint64_t pos = kFileHeaderSize;
  std::vector<uint8_t> body;
  while (true) {
    const std::string at = name + ": record at offset " + std::to_string(pos);
    if (pos == size)
      throw Error(name + ": truncated (no End record; file ends at offset " + std::to_string(pos) +
                  ")");
    uint8_t rh[kRecordHeaderSize];
    if (size - pos < kRecordHeaderSize || !ReadAt(in, pos, rh, kRecordHeaderSize)) {
      throw Error(at + ": truncated record header (" + std::to_string(size - pos) +
                  " of 28 bytes)");
    }
    const uint32_t magic = GetU32(rh), type = GetU32(rh + 4), node_id = GetU32(rh + 8);
    const uint32_t fields_size = GetU32(rh + 12), payload_size = GetU32(rh + 16);
    if (magic != kRecordMagic)
      throw Error(at + ": bad record magic " + Hex(magic) + " (expected 0x52494e)");
    if (fields_size < kRecordHeaderSize) {
      throw Error(at + ": fields size " + std::to_string(fields_size) +
                  " smaller than the 28-byte header");
    }
    if (uint64_t(fields_size) + payload_size > size - pos) {
      throw Error(at + " (" + RecordName(type) + "): truncated (needs " +
                  std::to_string(uint64_t(fields_size) + payload_size) + " bytes, file has " +
                  std::to_string(size - pos) + " left)");
    }
    body.resize(fields_size - kRecordHeaderSize);
    if (!body.empty() && !ReadAt(in, pos + kRecordHeaderSize, body.data(), body.size())) {
      throw Error(at + ": read error");
    }
    BodyReader reader(body, at + " (" + RecordName(type) + ")");
    const uint64_t payload_offset = pos + fields_size;
    const bool is_end = RecordType(type) == RecordType::kEnd;
    ContainerNode* node = nullptr;
    if (!is_end && RecordType(type) != RecordType::kNodeAdded) {
      node = find_node(node_id);
      if (node == nullptr)
        throw Error(at + " (" + RecordName(type) + "): unknown node id " + std::to_string(node_id));
    }
    switch (RecordType(type)) {
      case RecordType::kNodeAdded: {
        if (find_node(node_id) != nullptr)
          throw Error(at + ": node id " + std::to_string(node_id) + " added twice");
        ContainerNode added;
        added.id = node_id;
        added.name = reader.String("node name");
        added.node_type = reader.U32("node type");
        added.codec = reader.U32("codec");
        added.frame_count = reader.U32("frame count");
        reader.U64("min timestamp");
        added.max_timestamp_us = reader.U64("max timestamp");
        added.seek_table_offset = reader.U64("seek table position");
        container.nodes.push_back(std::move(added));
        break;
      }
      case RecordType::kIntProperty:
      case RecordType::kRealProperty:
      case RecordType::kStringProperty:
      case RecordType::kGeneralProperty: {
        const std::string prop = reader.String("property name");
        const uint32_t data_size = reader.U32("property size");
        const uint8_t* data = reader.Take(data_size, "property value");
        if (RecordType(type) == RecordType::kIntProperty ||
            RecordType(type) == RecordType::kRealProperty) {
          if (data_size != 8) {
            throw Error(at + ": property " + prop + " has " + std::to_string(data_size) +
                        " bytes (expected 8)");
          }
          if (RecordType(type) == RecordType::kIntProperty) {
            node->int_properties[prop] = GetU64(data);
          } else {
            const uint64_t bits = GetU64(data);
            double value;
            std::memcpy(&value, &bits, 8);
            node->real_properties[prop] = value;
          }
        } else {
          node->general_properties[prop] =
              std::string(reinterpret_cast<const char*>(data), data_size);
        }
        break;
      }
      case RecordType::kNewData: {
        FrameRecord frame;
        frame.timestamp_us = reader.U64("timestamp");
        frame.frame_id = reader.U32("frame id");
        frame.record_offset = pos;
        frame.payload_offset = payload_offset;
        frame.payload_size = payload_size;
        node->frames.push_back(frame);
        break;
      }
      case RecordType::kDataBegin:
        reader.U32("frame count");
        reader.U64("max timestamp");
        break;
      case RecordType::kStateReady:
      case RecordType::kNodeRemoved:
      case RecordType::kSeekTable:
      case RecordType::kEnd:
        break;
      default:
        throw Error(at + ": unknown record type " + std::to_string(type));
    }
    if (is_end) {
      container.has_end_record = true;
      break;
    }
    pos = payload_offset + payload_size;
  }
  return container;
}

void ValidateDepthStream(const Container& container, std::istream& in, const std::string& name) {
  const ContainerNode* depth = container.FindNode(NodeType::kDepth);
  if (depth == nullptr) throw Error(name + ": no depth stream (expected a node of type 2)");
  const std::string where = name + ": depth node '" + depth->name + "'";
  int width = 0, height = 0, fps = 0;
  if (!depth->MapOutputMode(&width, &height, &fps)) {
    throw Error(where +
                ": missing or malformed xnMapOutputMode (expected 12 bytes: width, height, fps)");
  }
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096) {
    throw Error(where + ": implausible map output mode " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  if (depth->general_properties.count("xnCropping") == 0) {
    throw Error(where + ": missing xnCropping (OpenNI2 drops every frame without it)");
  }
  if (depth->codec != kCodecNone && depth->codec != kCodec16zT && depth->codec != kCodec16zP) {
    throw Error(where + ": unsupported depth codec '" + CodecName(depth->codec) +
                "' (expected NONE, 16zT or 16zP)");
  }
  if (depth->codec == kCodec16zT && depth->int_properties.count("xnDeviceMaxDepth") == 0) {
    throw Error(where + ": 16zT without xnDeviceMaxDepth (OpenNI2 cannot open it)");
  }
  if (depth->frames.empty()) throw Error(where + ": zero frames");
  if (depth->frame_count != depth->frames.size()) {
    throw Error(where + ": NodeAdded says " + std::to_string(depth->frame_count) +
                " frames but the file holds " + std::to_string(depth->frames.size()));
  }
  const size_t pixels = size_t(width) * size_t(height);
  std::vector<uint8_t> payload;
  std::vector<uint16_t> decoded;
  for (size_t i = 0; i < depth->frames.size(); ++i) {
    const FrameRecord& frame = depth->frames[i];
    const std::string at = where + ": frame " + std::to_string(i + 1) + " (offset " +
                           std::to_string(frame.record_offset) + ")";
    payload.resize(frame.payload_size);
    if (!payload.empty() && !ReadAt(in, frame.payload_offset, payload.data(), payload.size())) {
      throw Error(at + ": read error");
    }
    size_t values = 0;
    std::string what;
    if (depth->codec == kCodecNone) {
      values = payload.size() / 2;
      if (payload.size() % 2 != 0) what = "odd payload size";
    } else {
      const bool ok = depth->codec == kCodec16zT
                          ? Decode16zT(payload.data(), payload.size(), pixels, &decoded, &what)
                          : Decode16z(payload.data(), payload.size(), pixels, &decoded, &what);
      values = ok ? decoded.size() : 0;
    }
    if (!what.empty())
      throw Error(at + ": corrupt " + CodecName(depth->codec) + " payload (" + what + ")");
    if (values != pixels) {
      throw Error(at + ": wrong size (" + std::to_string(values) + " depth values, expected " +
                  std::to_string(width) + "x" + std::to_string(height) + " = " +
                  std::to_string(pixels) + ")");
    }
  }
}

// ---- 16z
// -------------------------------------------------------------------------------------------
namespace {

/// Appends the 16z code of values[1..count) (values[0] is written by the caller), byte-exact with
/// OpenNI's XnStreamCompressDepth16Z: |d| <= 6 as a nibble d + 6 (two per byte, high first), runs
/// of the "no change" byte 0x66 as 0xE0 + n, else an escape nibble F followed by d + 192 or the
/// value big-endian.
void Encode16zTail(const uint16_t* values, size_t count, std::vector<uint8_t>* out) {
  uint16_t last = values[0];
  uint8_t stage = 0, out_char = 0, zeros = 0;
  for (size_t i = 1; i < count; ++i) {
    const uint16_t current = values[i];
    int16_t diff = int16_t(uint16_t(last - current));
    const uint16_t abs_diff = uint16_t(std::abs(int(diff)));
    if (abs_diff <= 6) {
      diff = int16_t(diff + 6);
      if (stage == 0) {
        out_char = uint8_t(diff << 4);
        stage = 1;
      } else {
        out_char = uint8_t(out_char + uint8_t(diff));
        if (out_char == 0x66) {
          if (++zeros == 15) {
            out->push_back(0xEF);
            zeros = 0;
          }
        } else {
          if (zeros != 0) {
            out->push_back(uint8_t(0xE0 + zeros));
            zeros = 0;
          }
          out->push_back(out_char);
        }
        stage = 0;
      }
    } else {
      if (zeros != 0) {
        out->push_back(uint8_t(0xE0 + zeros));
        zeros = 0;
      }
      if (stage == 0) {
        out_char = 0xFF;
      } else {
        out_char = uint8_t(out_char + 0x0F);
        stage = 0;
      }
      out->push_back(out_char);
      if (abs_diff <= 63) {
        out->push_back(uint8_t(diff + 192));
      } else {
        out->push_back(uint8_t(current >> 8));
        out->push_back(uint8_t(current & 0xFF));
      }
    }
    last = current;
  }
  // Same closing order as OpenNI (a pending nibble before a pending zero run: both repeat one
  // value).
  if (stage != 0) out->push_back(uint8_t(out_char + 0x0D));
  if (zeros != 0) out->push_back(uint8_t(0xE0 + zeros));
}

/// Decodes a 16z stream starting at data[0] (first value raw) into `out`, like
/// XnStreamUncompressDepth16Z but bounds-checked on input and output.
bool Decode16zStream(const uint8_t* data, size_t size, size_t max_count, std::vector<uint16_t>* out,
                     std::string* what) {
  out->clear();
  if (size < 2) {
    *what = "shorter than 2 bytes";
    return false;
  }
  if (max_count == 0) {
    *what = "no room for values";
    return false;
  }
  out->reserve(max_count);
  uint16_t last = GetU16(data);
  out->push_back(last);
  size_t i = 2;
  auto emit = [&](uint16_t v) {
    if (out->size() >= max_count) {
      *what = "more than " + std::to_string(max_count) + " values";
      return false;
    }
    out->push_back(v);
    return true;
  };
  // Escape: a byte with the top bit set is a difference (minus 192), else a big-endian absolute
  // value.
  auto escape = [&]() {
    if (i >= size) {
      *what = "escape at the end of the stream";
      return false;
    }
    const uint8_t b = data[i];
    if (b & 0x80) {
      last = uint16_t(last - (int(b) - 192));
      ++i;
    } else {
      if (i + 1 >= size) {
        *what = "absolute value cut at the end of the stream";
        return false;
      }
      last = uint16_t((b << 8) + data[i + 1]);
      i += 2;
    }
    return emit(last);
  };
  while (i < size) {
    const uint8_t c = data[i];
    if (c < 0xE0) {
      const int high = c >> 4, low = c & 0x0F;
      last = uint16_t(last - (high - 6));
      if (!emit(last)) return false;
      if (low != 0x0F) {
        if (low != 0x0D) {
          last = uint16_t(last - (low - 6));
          if (!emit(last)) return false;
        }
        ++i;
      } else {
        ++i;
        if (!escape()) return false;
      }
    } else if (c == 0xFF) {
      ++i;
      if (!escape()) return false;
    } else {
      for (int n = c - 0xE0; n > 0; --n) {
        if (!emit(last) || !emit(last)) return false;
      }
      ++i;
    }
  }
  return true;
}

}  // namespace

std::vector<uint8_t> Encode16z(const uint16_t* values, size_t count) {
  std::vector<uint8_t> out;
  if (count == 0) return out;
  out.reserve(count);
  out.push_back(uint8_t(values[0] & 0xFF));
  out.push_back(uint8_t(values[0] >> 8));
  Encode16zTail(values, count, &out);
  return out;
}

std::vector<uint8_t> Encode16zT(const uint16_t* values, size_t count, uint16_t max_value) {
  CYLHON_CHECK(count > 0);
  std::vector<uint16_t> index_of(size_t(max_value), 0);
  std::vector<uint8_t> used(size_t(max_value), 0);
  for (size_t i = 0; i < count; ++i) {
    CYLHON_CHECK(values[i] < max_value);
    used[values[i]] = 1;
  }
  std::vector<uint8_t> out;
  out.reserve(count);
  out.resize(2);
  uint16_t table_size = 0;
  for (size_t v = 0; v < max_value; ++v) {
    if (used[v]) {
      index_of[v] = table_size++;
      out.push_back(uint8_t(v & 0xFF));
      out.push_back(uint8_t(v >> 8));
    }
  }
  out[0] = uint8_t(table_size & 0xFF);
  out[1] = uint8_t(table_size >> 8);
  std::vector<uint16_t> indices(count);
  for (size_t i = 0; i < count; ++i) indices[i] = index_of[values[i]];
  out.push_back(uint8_t(indices[0] & 0xFF));
  out.push_back(uint8_t(indices[0] >> 8));
  Encode16zTail(indices.data(), count, &out);
  return out;
}

bool Decode16z(const uint8_t* data, size_t size, size_t max_count, std::vector<uint16_t>* out,
               std::string* what) {
  return Decode16zStream(data, size, max_count, out, what);
}

bool Decode16zT(const uint8_t* data, size_t size, size_t max_count, std::vector<uint16_t>* out,
                std::string* what) {
  if (size < 2) {
    *what = "shorter than 2 bytes";
    return false;
  }
  const size_t table_size = GetU16(data);
  if (2 + 2 * table_size > size) {
    *what = "table of " + std::to_string(table_size) + " values runs past the payload";
    return false;
  }
  std::vector<uint16_t> table(table_size);
  for (size_t i = 0; i < table_size; ++i) table[i] = GetU16(data + 2 + 2 * i);
  const size_t offset = 2 + 2 * table_size;
  if (!Decode16zStream(data + offset, size - offset, max_count, out, what)) return false;
  for (uint16_t& value : *out) {
    if (value >= table_size) {
      *what = "table index " + std::to_string(value) + " out of range (table has " +
              std::to_string(table_size) + ")";
      out->clear();
      return false;
    }
    value = table[value];
  }
  return true;
}

// ---- writer
// ----------------------------------------------------------------------------------------

ContainerWriter::ContainerWriter(std::ostream& out) : out_(out) {
  std::string header = "NI10";
  header.push_back(1);  // version 1.0.1.0: u8 major, u8 minor, u16 maintenance, u32 build
  header.push_back(0);
  PutU16(&header, 1);
  PutU32(&header, 0);
  PutU64(&header, ~uint64_t(0));  // global max timestamp: the recorder writes all ones
  PutU32(&header, 0);             // max node id, patched in Finish()
  out_.write(header.data(), std::streamsize(header.size()));
}

uint64_t ContainerWriter::Tell() const { return uint64_t(out_.tellp()); }

void ContainerWriter::WriteRecord(uint32_t type, uint32_t node, const std::string& fields,
                                  const void* payload, size_t payload_size, uint64_t undo) {
  std::string header;
  PutU32(&header, kRecordMagic);
  PutU32(&header, type);
  PutU32(&header, node);
  PutU32(&header, uint32_t(kRecordHeaderSize + fields.size()));
  PutU32(&header, uint32_t(payload_size));
  PutU64(&header, undo);
  out_.write(header.data(), std::streamsize(header.size()));
  out_.write(fields.data(), std::streamsize(fields.size()));
  if (payload_size > 0)
    out_.write(static_cast<const char*>(payload), std::streamsize(payload_size));
}

void ContainerWriter::WriteNodeAdded(uint32_t node, uint32_t frame_count, uint64_t max_ts,
                                     uint64_t seek_pos) {
  const NodeState& state = nodes_[node - 1];
  std::string fields;
  PutString(&fields, state.name);
  PutU32(&fields, state.type);
  PutU32(&fields, state.codec);
  PutU32(&fields, frame_count);
  PutU64(&fields, 0);  // min timestamp
  PutU64(&fields, max_ts);
  PutU64(&fields, seek_pos);
  WriteRecord(uint32_t(RecordType::kNodeAdded), node, fields, nullptr, 0, 0);
}

uint32_t ContainerWriter::AddNode(const std::string& name, NodeType type, uint32_t codec) {
  CYLHON_CHECK(!finished_);
  NodeState state;
  state.name = name;
  state.type = uint32_t(type);
  state.codec = codec;
  state.node_added_offset = Tell();
  nodes_.push_back(state);
  const uint32_t id = uint32_t(nodes_.size());
  WriteNodeAdded(id, ~uint32_t(0), ~uint64_t(0), 0);  // placeholder, as the recorder does
  return id;
}

uint64_t ContainerWriter::PropertyUndo(uint32_t node, const std::string& name) {
  // Undo position = the previous record of the same property of this node (0 for the first).
  auto& last = nodes_[node - 1].last_property_offset;
  const uint64_t here = Tell();
  const auto it = last.find(name);
  const uint64_t undo = it == last.end() ? 0 : it->second;
  last[name] = here;
  return undo;
}

void ContainerWriter::AddInt(uint32_t node, const std::string& name, uint64_t value) {
  CYLHON_CHECK(node >= 1 && node <= nodes_.size());
  std::string fields;
  PutString(&fields, name);
  PutU32(&fields, 8);
  PutU64(&fields, value);
  WriteRecord(uint32_t(RecordType::kIntProperty), node, fields, nullptr, 0,
              PropertyUndo(node, name));
}

void ContainerWriter::AddReal(uint32_t node, const std::string& name, double value) {
  CYLHON_CHECK(node >= 1 && node <= nodes_.size());
  uint64_t bits;
  std::memcpy(&bits, &value, 8);
  std::string fields;
  PutString(&fields, name);
  PutU32(&fields, 8);
  PutU64(&fields, bits);
  WriteRecord(uint32_t(RecordType::kRealProperty), node, fields, nullptr, 0,
              PropertyUndo(node, name));
}

void ContainerWriter::AddGeneral(uint32_t node, const std::string& name, const void* data,
                                 size_t size) {
  CYLHON_CHECK(node >= 1 && node <= nodes_.size());
  std::string fields;
  PutString(&fields, name);
  PutU32(&fields, uint32_t(size));
  fields.append(static_cast<const char*>(data), size);
  WriteRecord(uint32_t(RecordType::kGeneralProperty), node, fields, nullptr, 0,
              PropertyUndo(node, name));
}

void ContainerWriter::BeginData() {
  for (uint32_t id = 1; id <= nodes_.size(); ++id) {
    WriteRecord(uint32_t(RecordType::kStateReady), id, std::string(), nullptr, 0, 0);
    std::string fields;
    PutU32(&fields, ~uint32_t(0));
    PutU64(&fields, ~uint64_t(0));
    WriteRecord(uint32_t(RecordType::kDataBegin), id, fields, nullptr, 0, 0);
  }
}

void ContainerWriter::AddFrame(uint32_t node, uint64_t timestamp_us, const void* payload,
                               size_t size) {
  CYLHON_CHECK(node >= 1 && node <= nodes_.size() && !finished_);
  NodeState& state = nodes_[node - 1];
  const uint64_t here = Tell();
  std::string fields;
  PutU64(&fields, timestamp_us);
  PutU32(&fields, uint32_t(state.seek_entries.size() + 1));
  WriteRecord(uint32_t(RecordType::kNewData), node, fields, payload, size,
              state.last_new_data_offset);
  state.last_new_data_offset = here;
  state.last_timestamp = timestamp_us;
  state.seek_entries.push_back({timestamp_us, here});
}

void ContainerWriter::Finish() {
  CYLHON_CHECK(!finished_);
  finished_ = true;
  std::vector<uint64_t> seek_table_offsets;
  for (uint32_t id = 1; id <= nodes_.size(); ++id) {
    const NodeState& state = nodes_[id - 1];
    WriteRecord(uint32_t(RecordType::kNodeRemoved), id, std::string(), nullptr, 0,
                state.node_added_offset);
    seek_table_offsets.push_back(Tell());
    std::string table(
        20, '\0');  // entry 0 is all zeros; then {u64 ts, u32 configuration id, u64 position}
    for (const NodeState::Entry& entry : state.seek_entries) {
      PutU64(&table, entry.timestamp);
      PutU32(&table, 0);
      PutU64(&table, entry.offset);
    }
    WriteRecord(uint32_t(RecordType::kSeekTable), id, std::string(), table.data(), table.size(), 0);
  }
  WriteRecord(uint32_t(RecordType::kEnd), 0, std::string(), nullptr, 0, 0);
  const std::streampos end = out_.tellp();
  for (uint32_t id = 1; id <= nodes_.size(); ++id) {
    const NodeState& state = nodes_[id - 1];
    out_.seekp(std::streamoff(state.node_added_offset));
    WriteNodeAdded(id, uint32_t(state.seek_entries.size()), state.last_timestamp,
                   seek_table_offsets[id - 1]);
  }
  std::string max_id;
  PutU32(&max_id, uint32_t(nodes_.size()));
  out_.seekp(20);
  out_.write(max_id.data(), 4);
  out_.seekp(end);
  out_.flush();
}

}  // namespace oni
}  // namespace cylhon
