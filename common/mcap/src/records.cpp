// Binary form of each MCAP record (field order and widths from the specification's record tables).
#include "flydar/mcap/records.hpp"

#include <cstdio>

#include "codec.hpp"

namespace flydar::mcap {
namespace {

using namespace codec;

void content(Bytes& o, const Header& r) {
  put_string(o, r.profile);
  put_string(o, r.library);
}
void content(Bytes& o, const Footer& r) {
  put_u64(o, r.summary_start);
  put_u64(o, r.summary_offset_start);
  put_u32(o, r.summary_crc);
}
void content(Bytes& o, const Schema& r) {
  put_u16(o, r.id);
  put_string(o, r.name);
  put_string(o, r.encoding);
  put_bytes_u32(o, r.data);
}
void content(Bytes& o, const Channel& r) {
  put_u16(o, r.id);
  put_u16(o, r.schema_id);
  put_string(o, r.topic);
  put_string(o, r.message_encoding);
  put_string_map(o, r.metadata);
}
void content(Bytes& o, const Message& r) {
  put_u16(o, r.channel_id);
  put_u32(o, r.sequence);
  put_u64(o, r.log_time);
  put_u64(o, r.publish_time);
  put_raw(o, r.data);
}
void content(Bytes& o, const Chunk& r) {
  put_u64(o, r.message_start_time);
  put_u64(o, r.message_end_time);
  put_u64(o, r.uncompressed_size);
  put_u32(o, r.uncompressed_crc);
  put_string(o, r.compression);
  put_bytes_u64(o, r.records);
}
void content(Bytes& o, const MessageIndex& r) {
  put_u16(o, r.channel_id);
  put_u32(o, static_cast<std::uint32_t>(r.records.size() * 16));
  for (const auto& [t, off] : r.records) {
    put_u64(o, t);
    put_u64(o, off);
  }
}
void content(Bytes& o, const ChunkIndex& r) {
  put_u64(o, r.message_start_time);
  put_u64(o, r.message_end_time);
  put_u64(o, r.chunk_start_offset);
  put_u64(o, r.chunk_length);
  put_u16_u64_map(o, r.message_index_offsets);
  put_u64(o, r.message_index_length);
  put_string(o, r.compression);
  put_u64(o, r.compressed_size);
  put_u64(o, r.uncompressed_size);
}
void attachment_fields(Bytes& o, const Attachment& r) {
  put_u64(o, r.log_time);
  put_u64(o, r.create_time);
  put_string(o, r.name);
  put_string(o, r.media_type);
  put_bytes_u64(o, r.data);
}
void content(Bytes& o, const Attachment& r) {
  attachment_fields(o, r);
  put_u32(o, r.crc);
}
void content(Bytes& o, const AttachmentIndex& r) {
  put_u64(o, r.offset);
  put_u64(o, r.length);
  put_u64(o, r.log_time);
  put_u64(o, r.create_time);
  put_u64(o, r.data_size);
  put_string(o, r.name);
  put_string(o, r.media_type);
}
void content(Bytes& o, const Statistics& r) {
  put_u64(o, r.message_count);
  put_u16(o, r.schema_count);
  put_u32(o, r.channel_count);
  put_u32(o, r.attachment_count);
  put_u32(o, r.metadata_count);
  put_u32(o, r.chunk_count);
  put_u64(o, r.message_start_time);
  put_u64(o, r.message_end_time);
  put_u16_u64_map(o, r.channel_message_counts);
}
void content(Bytes& o, const Metadata& r) {
  put_string(o, r.name);
  put_string_map(o, r.metadata);
}
void content(Bytes& o, const MetadataIndex& r) {
  put_u64(o, r.offset);
  put_u64(o, r.length);
  put_string(o, r.name);
}
void content(Bytes& o, const SummaryOffset& r) {
  put_u8(o, r.group_opcode);
  put_u64(o, r.group_start);
  put_u64(o, r.group_length);
}
void content(Bytes& o, const DataEnd& r) { put_u32(o, r.data_section_crc); }
void content(Bytes& o, const UnknownRecord& r) { put_raw(o, r.content); }

template <class T>
constexpr std::uint8_t opcode_of() {
  if constexpr (std::is_same_v<T, Header>) return 0x01;
  if constexpr (std::is_same_v<T, Footer>) return 0x02;
  if constexpr (std::is_same_v<T, Schema>) return 0x03;
  if constexpr (std::is_same_v<T, Channel>) return 0x04;
  if constexpr (std::is_same_v<T, Message>) return 0x05;
  if constexpr (std::is_same_v<T, Chunk>) return 0x06;
  if constexpr (std::is_same_v<T, MessageIndex>) return 0x07;
  if constexpr (std::is_same_v<T, ChunkIndex>) return 0x08;
  if constexpr (std::is_same_v<T, Attachment>) return 0x09;
  if constexpr (std::is_same_v<T, AttachmentIndex>) return 0x0A;
  if constexpr (std::is_same_v<T, Statistics>) return 0x0B;
  if constexpr (std::is_same_v<T, Metadata>) return 0x0C;
  if constexpr (std::is_same_v<T, MetadataIndex>) return 0x0D;
  if constexpr (std::is_same_v<T, SummaryOffset>) return 0x0E;
  if constexpr (std::is_same_v<T, DataEnd>) return 0x0F;
  return 0;
}

Header parse_header(ByteReader& r) {
  Header h;
  h.profile = r.string("profile");
  h.library = r.string("library");
  return h;
}
Footer parse_footer(ByteReader& r) {
  Footer f;
  f.summary_start = r.u64("summary_start");
  f.summary_offset_start = r.u64("summary_offset_start");
  f.summary_crc = r.u32("summary_crc");
  return f;
}
Schema parse_schema(ByteReader& r) {
  Schema s;
  s.id = r.u16("id");
  s.name = r.string("name");
  s.encoding = r.string("encoding");
  s.data = r.bytes_u32("data");
  return s;
}
Channel parse_channel(ByteReader& r) {
  Channel c;
  c.id = r.u16("id");
  c.schema_id = r.u16("schema_id");
  c.topic = r.string("topic");
  c.message_encoding = r.string("message_encoding");
  c.metadata = r.string_map("metadata");
  return c;
}
Message parse_message(ByteReader& r) {
  Message m;
  m.channel_id = r.u16("channel_id");
  m.sequence = r.u32("sequence");
  m.log_time = r.u64("log_time");
  m.publish_time = r.u64("publish_time");
  const ByteSpan data = r.rest();
  m.data.assign(data.begin(), data.end());
  return m;
}
Chunk parse_chunk(ByteReader& r) {
  Chunk c;
  c.message_start_time = r.u64("message_start_time");
  c.message_end_time = r.u64("message_end_time");
  c.uncompressed_size = r.u64("uncompressed_size");
  c.uncompressed_crc = r.u32("uncompressed_crc");
  c.compression = r.string("compression");
  const ByteSpan records = r.bytes_u64_view("records");
  c.records.assign(records.begin(), records.end());
  return c;
}
MessageIndex parse_message_index(ByteReader& r) {
  MessageIndex mi;
  mi.channel_id = r.u16("channel_id");
  const std::uint32_t n = r.u32("records");
  if (n % 16 != 0)
    throw FormatError("MessageIndex record: records array length " + std::to_string(n) + " is not a multiple of 16");
  if (n > r.remaining()) throw FormatError("MessageIndex record: records array runs past the record");
  mi.records.reserve(n / 16);
  for (std::uint32_t i = 0; i < n / 16; ++i) {
    const std::uint64_t t = r.u64("records.log_time");
    mi.records.emplace_back(t, r.u64("records.offset"));
  }
  return mi;
}
ChunkIndex parse_chunk_index(ByteReader& r) {
  ChunkIndex c;
  c.message_start_time = r.u64("message_start_time");
  c.message_end_time = r.u64("message_end_time");
  c.chunk_start_offset = r.u64("chunk_start_offset");
  c.chunk_length = r.u64("chunk_length");
  c.message_index_offsets = r.u16_u64_map("message_index_offsets");
  c.message_index_length = r.u64("message_index_length");
  c.compression = r.string("compression");
  c.compressed_size = r.u64("compressed_size");
  c.uncompressed_size = r.u64("uncompressed_size");
  return c;
}
Attachment parse_attachment(ByteReader& r) {
  Attachment a;
  a.log_time = r.u64("log_time");
  a.create_time = r.u64("create_time");
  a.name = r.string("name");
  a.media_type = r.string("media_type");
  const ByteSpan data = r.bytes_u64_view("data");
  a.data.assign(data.begin(), data.end());
  a.crc = r.u32("crc");
  return a;
}
AttachmentIndex parse_attachment_index(ByteReader& r) {
  AttachmentIndex a;
  a.offset = r.u64("offset");
  a.length = r.u64("length");
  a.log_time = r.u64("log_time");
  a.create_time = r.u64("create_time");
  a.data_size = r.u64("data_size");
  a.name = r.string("name");
  a.media_type = r.string("media_type");
  return a;
}
Statistics parse_statistics(ByteReader& r) {
  Statistics s;
  s.message_count = r.u64("message_count");
  s.schema_count = r.u16("schema_count");
  s.channel_count = r.u32("channel_count");
  s.attachment_count = r.u32("attachment_count");
  s.metadata_count = r.u32("metadata_count");
  s.chunk_count = r.u32("chunk_count");
  s.message_start_time = r.u64("message_start_time");
  s.message_end_time = r.u64("message_end_time");
  s.channel_message_counts = r.u16_u64_map("channel_message_counts");
  return s;
}
Metadata parse_metadata(ByteReader& r) {
  Metadata m;
  m.name = r.string("name");
  m.metadata = r.string_map("metadata");
  return m;
}
MetadataIndex parse_metadata_index(ByteReader& r) {
  MetadataIndex m;
  m.offset = r.u64("offset");
  m.length = r.u64("length");
  m.name = r.string("name");
  return m;
}
SummaryOffset parse_summary_offset(ByteReader& r) {
  SummaryOffset s;
  s.group_opcode = r.u8("group_opcode");
  s.group_start = r.u64("group_start");
  s.group_length = r.u64("group_length");
  return s;
}

}  // namespace

void append_record(Bytes& out, const Record& record) {
  std::visit(
      [&out](const auto& r) {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, UnknownRecord>) {
          put_u8(out, r.opcode);
        } else {
          put_u8(out, opcode_of<T>());
        }
        const std::size_t len_at = out.size();
        put_u64(out, 0);
        content(out, r);
        patch_u64(out, len_at, out.size() - len_at - 8);
      },
      record);
}

Bytes attachment_crc_input(const Attachment& attachment) {
  Bytes b;
  attachment_fields(b, attachment);
  return b;
}

Record parse_record(std::uint8_t opcode, ByteSpan content) {
  const std::string what = opcode_name(opcode) + " record";
  ByteReader r(content, what);
  switch (opcode) {
    case 0x01:
      return parse_header(r);
    case 0x02:
      return parse_footer(r);
    case 0x03:
      return parse_schema(r);
    case 0x04:
      return parse_channel(r);
    case 0x05:
      return parse_message(r);
    case 0x06:
      return parse_chunk(r);
    case 0x07:
      return parse_message_index(r);
    case 0x08:
      return parse_chunk_index(r);
    case 0x09:
      return parse_attachment(r);
    case 0x0A:
      return parse_attachment_index(r);
    case 0x0B:
      return parse_statistics(r);
    case 0x0C:
      return parse_metadata(r);
    case 0x0D:
      return parse_metadata_index(r);
    case 0x0E:
      return parse_summary_offset(r);
    case 0x0F:
      return DataEnd{r.u32("data_section_crc")};
    default:
      return UnknownRecord{opcode, Bytes(content.begin(), content.end())};
  }
}

std::string opcode_name(std::uint8_t opcode) {
  static constexpr const char* kNames[] = {"",           "Header",        "Footer",          "Schema",
                                           "Channel",    "Message",       "Chunk",           "MessageIndex",
                                           "ChunkIndex", "Attachment",    "AttachmentIndex", "Statistics",
                                           "Metadata",   "MetadataIndex", "SummaryOffset",   "DataEnd"};
  if (opcode >= 0x01 && opcode <= 0x0F) return kNames[opcode];
  char buf[24];
  std::snprintf(buf, sizeof buf, "opcode 0x%02x", opcode);
  return buf;
}

}  // namespace flydar::mcap
