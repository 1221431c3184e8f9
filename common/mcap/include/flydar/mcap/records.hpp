#pragma once
// MCAP records as plain structs, and their binary form.
//
// MCAP (https://mcap.dev/spec, format version 0) is a container of timestamped pub/sub messages:
//   <magic><Header><data section>[<summary section>][<summary offset section>]<Footer><magic>
// Each section is a sequence of records <opcode u8><content length u64><content>; integers are
// little-endian, strings and maps carry a u32 byte length, Chunk/Attachment payloads a u64 length.
// This header holds one struct per record type of the specification (opcodes 0x01-0x0F) and the
// functions that turn a record into bytes and back. Parsing never trusts a length: a field that
// runs past its record is a FormatError naming the record and the field, never a crash.
#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace flydar::mcap {

using Bytes = std::vector<std::uint8_t>;
using ByteSpan = std::span<const std::uint8_t>;
using KeyValues = std::map<std::string, std::string>;

inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
// Bytes of a record's opcode and length prefix.
inline constexpr std::uint64_t kRecordPrefixBytes = 9;

enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

// Malformed input: the message names the record, the field and the byte offset where known.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Header {
  std::string profile;  // "" or e.g. "ros2"; Flydar leaves it empty (omgidl + cdr need none)
  std::string library;  // free-form writer name
  bool operator==(const Header&) const = default;
};

struct Footer {
  std::uint64_t summary_start = 0;         // file offset of the summary section, 0 if none
  std::uint64_t summary_offset_start = 0;  // file offset of the summary offset section, 0 if none
  std::uint32_t summary_crc = 0;           // CRC32 of summary start .. footer's summary_offset_start field
  bool operator==(const Footer&) const = default;
};

struct Schema {
  std::uint16_t id = 0;  // never 0
  std::string name;      // e.g. "flydar::msg::ImuSample"
  std::string encoding;  // e.g. "omgidl"
  Bytes data;            // e.g. the IDL text
  bool operator==(const Schema&) const = default;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;   // 0: no schema
  std::string topic;             // e.g. "flydar/imu"
  std::string message_encoding;  // e.g. "cdr"
  KeyValues metadata;
  bool operator==(const Channel&) const = default;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      // ns: when the recorder received it
  std::uint64_t publish_time = 0;  // ns: when it was published (log_time if unknown)
  Bytes data;
  bool operator==(const Message&) const = default;
};

struct Chunk {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;  // 0: not checked
  std::string compression;             // "" or "zstd" (this library); "lz4" is reported unsupported
  Bytes records;                       // compressed records
  bool operator==(const Chunk&) const = default;
};

struct MessageIndex {
  std::uint16_t channel_id = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> records;  // (log_time, offset in uncompressed chunk)
  bool operator==(const MessageIndex&) const = default;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;                          // file offset of the Chunk record
  std::uint64_t chunk_length = 0;                                // bytes of the Chunk record, prefix included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel -> file offset
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
  bool operator==(const ChunkIndex&) const = default;
};

struct Attachment {
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::string name;
  std::string media_type;  // MIME type
  Bytes data;
  std::uint32_t crc = 0;  // CRC32 of the preceding fields; 0: not checked (the writer fills it)
  bool operator==(const Attachment&) const = default;
};

struct AttachmentIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string media_type;
  bool operator==(const AttachmentIndex&) const = default;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  bool operator==(const Statistics&) const = default;
};

struct Metadata {
  std::string name;  // e.g. "flydar.recording"
  KeyValues metadata;
  bool operator==(const Metadata&) const = default;
};

struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
  bool operator==(const MetadataIndex&) const = default;
};

struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
  bool operator==(const SummaryOffset&) const = default;
};

struct DataEnd {
  std::uint32_t data_section_crc = 0;  // CRC32 of every byte from the file start to this record
  bool operator==(const DataEnd&) const = default;
};

// A record of an opcode this library does not know (allowed by the specification: skipped).
struct UnknownRecord {
  std::uint8_t opcode = 0;
  Bytes content;
  bool operator==(const UnknownRecord&) const = default;
};

using Record =
    std::variant<Header, Footer, Schema, Channel, Message, Chunk, MessageIndex, ChunkIndex, Attachment, AttachmentIndex,
                 Statistics, Metadata, MetadataIndex, SummaryOffset, DataEnd, UnknownRecord>;

// Appends <opcode><length><content> of `record` to `out`. An Attachment's crc is written as given.
void append_record(Bytes& out, const Record& record);
// The content bytes of an Attachment record up to (not including) its crc field: what the crc covers.
Bytes attachment_crc_input(const Attachment& attachment);

// Parses the content of one record (without its 9-byte prefix). Fields added at the end by newer
// versions of the format are ignored, as the specification asks. Throws FormatError.
Record parse_record(std::uint8_t opcode, ByteSpan content);

// The name of an opcode for messages ("Chunk", "opcode 0x91").
std::string opcode_name(std::uint8_t opcode);

}  // namespace flydar::mcap
