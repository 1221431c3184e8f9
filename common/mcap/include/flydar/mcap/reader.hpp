#pragma once
// MCAP reader: messages in log-time order, filtered by topic and time, from complete files
// (through the summary and the chunk/message indexes) and from unfinished ones (a linear scan
// that keeps every complete chunk: the recovery mode after a crash, SIGKILL or power loss).
//
// Opening tries the footer and summary first. When they are missing or damaged (no footer,
// truncated file, summary CRC mismatch, summary_start 0) the reader falls back to scanning the
// data section record by record from the Header: each Chunk is decompressed and CRC-checked, its
// Schema and Channel records collected, and the scan stops at DataEnd, at the first record that
// runs past the end of the file (the torn tail of an unfinished file) or at a record whose length
// cannot be trusted. Everything skipped is listed in problems().
//
// Corrupt input never crashes or loops: every length is checked against what the file holds,
// allocations are bounded by ReaderOptions::max_record_bytes, each loop step consumes at least one
// record prefix. A chunk that fails its CRC or cannot be decompressed is skipped and listed in
// problems() (or throws FormatError with tolerate_bad_chunks = false).
//
//   mcap::Reader r("run.mcap");
//   auto cursor = r.messages({.topics = {"flydar/imu"}});
//   mcap::MessageView m;
//   while (cursor.next(m)) use(m.channel->topic, m.message.log_time, m.message.data);
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flydar/mcap/records.hpp"

namespace flydar::mcap {

struct ReaderOptions {
  bool force_scan = false;                      // ignore the summary and scan (what --recover does)
  bool validate_crcs = true;                    // chunk, attachment and summary CRCs
  bool tolerate_bad_chunks = true;              // skip a corrupt chunk (listed in problems()) instead of throwing
  std::uint64_t max_record_bytes = 1ull << 30;  // larger records (or chunks inflating beyond) are corrupt
};

struct MessageFilter {
  std::vector<std::string> topics;                                     // empty: every topic
  std::uint64_t start_time = 0;                                        // log_time >= start_time
  std::uint64_t end_time = std::numeric_limits<std::uint64_t>::max();  // log_time <= end_time
};

struct MessageView {
  const Channel* channel = nullptr;
  const Schema* schema = nullptr;  // nullptr if the channel has none
  Message message;
};

class Reader;

// Yields messages in log-time order (file order among equal times). Loads a chunk only when its
// earliest message is due, so memory holds the chunks that overlap in time, not the file.
class MessageCursor {
 public:
  ~MessageCursor();
  MessageCursor(MessageCursor&&) noexcept;
  MessageCursor& operator=(MessageCursor&&) noexcept;
  // False at the end. Throws FormatError on a corrupt chunk if the reader does not tolerate them.
  bool next(MessageView& out);

 private:
  friend class Reader;
  struct Impl;
  explicit MessageCursor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

class Reader {
 public:
  // Throws std::runtime_error if the file cannot be opened, FormatError if it is not MCAP at all
  // (no leading magic or Header).
  explicit Reader(const std::string& path, const ReaderOptions& options = {});
  // The same on bytes in memory (`name` stands for the path in messages).
  Reader(Bytes data, const ReaderOptions& options, const std::string& name = "<memory>");
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // True: read through a valid summary; false: recovered by a linear scan.
  bool indexed() const;
  // True if the file ends with a valid Footer and magic (it was closed properly).
  bool complete() const;
  // What was skipped or distrusted, one line each (empty for a sound file).
  const std::vector<std::string>& problems() const;

  const Header& header() const;
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;
  // The file's Statistics record, or counts gathered by the scan.
  const Statistics& statistics() const;
  // Chunk index records (from the summary, or rebuilt by the scan without message indexes).
  const std::vector<ChunkIndex>& chunk_indexes() const;
  const std::vector<MetadataIndex>& metadata_indexes() const;
  const std::vector<AttachmentIndex>& attachment_indexes() const;

  // Reads every Metadata / Attachment record (through the index or the scan).
  std::vector<Metadata> metadata() const;
  std::vector<Attachment> attachments() const;

  // The channel of a topic, or nullptr.
  const Channel* channel_by_topic(const std::string& topic) const;

  // Messages matching the filter, in log-time order. The cursor refers to this reader.
  MessageCursor messages(const MessageFilter& filter = {}) const;

  // Full check: scans the whole data section, verifies every chunk CRC and the data section CRC
  // (when the file has one). Returns the problems found (empty: the file is sound).
  std::vector<std::string> verify() const;

 private:
  friend class MessageCursor;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flydar::mcap
