#pragma once
// MCAP writer: chunked, indexed, with CRCs and optional zstd compression (see records.hpp).
//
// File layout written:
//   magic, Header                                   (written and flushed at open)
//   [Metadata | Attachment]...                      (as added, outside chunks)
//   Chunk, MessageIndex per channel in the chunk... (each chunk in one write, then fsync if asked)
//   Schema/Channel of channels that never got a message, DataEnd (data section CRC)
//   Schema..., Channel..., Statistics, ChunkIndex..., AttachmentIndex..., MetadataIndex...
//   SummaryOffset per group, Footer (summary CRC), magic
// A Schema and Channel record goes into the chunk that holds the channel's first message, so
// every complete chunk of an unfinished file can be decoded with what precedes it. A crash (or
// SIGKILL) loses at most the chunk being filled; a power loss too when fsync_chunks is on.
//
//   mcap::Writer w("run.mcap", {});
//   auto s = w.add_schema("flydar::msg::ImuSample", "omgidl", idl_text_bytes);
//   auto c = w.add_channel(s, "flydar/imu", "cdr");
//   w.write(c, seq, log_time_ns, publish_time_ns, cdr_bytes);
//   w.close();   // the destructor closes too, but cannot report errors
#include <cstdint>
#include <memory>
#include <string>

#include "flydar/mcap/compression.hpp"
#include "flydar/mcap/records.hpp"

namespace flydar::mcap {

struct WriterOptions {
  std::string profile;                  // Header.profile
  std::string library = "flydar_mcap";  // Header.library
  Compression compression = Compression::Zstd;
  int zstd_level = 3;
  std::uint64_t chunk_size_bytes = 1024 * 1024;  // a chunk is written once its records reach this size
  bool fsync_chunks = false;                     // fsync after every chunk (power-loss safety)
};

class Writer {
 public:
  // Creates (truncates) `path` and writes the magic and Header. Throws std::runtime_error.
  Writer(const std::string& path, const WriterOptions& options = {});
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Returns the id of an identical schema already added, or a new one (1, 2, ...).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, ByteSpan data);
  // schema_id 0 means none. Channel ids are 1, 2, ... Returns the id of an identical channel already added, or a new
  // one.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const KeyValues& metadata = {});
  // Appends one message to the current chunk (writing the chunk when it is full). Throws
  // std::invalid_argument for an unknown channel.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
             ByteSpan data);
  void write(const Message& message) {
    write(message.channel_id, message.sequence, message.log_time, message.publish_time, message.data);
  }
  // Metadata and attachments go to the data section at once (outside chunks) and into the summary index.
  void add_metadata(const Metadata& metadata);
  void add_attachment(const Attachment& attachment);  // its crc is computed here

  // Writes the current chunk now, if it holds anything (e.g. once a second from a recorder, so a
  // crash loses at most a second).
  void flush_chunk();
  // Writes the last chunk, the summary and the footer, and closes the file. Idempotent.
  void close();
  bool is_open() const;

  // Counts so far (message_count, chunk_count, ... as the Statistics record will hold them).
  const Statistics& statistics() const;
  // Bytes written to the file so far (the current chunk not included).
  std::uint64_t bytes_written() const;
  // Uncompressed bytes waiting in the current chunk.
  std::uint64_t pending_chunk_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flydar::mcap
