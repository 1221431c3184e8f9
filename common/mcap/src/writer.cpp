#include "flydar/mcap/writer.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "codec.hpp"
#include "file.hpp"

namespace flydar::mcap {

struct Writer::Impl {
  WriterOptions options;
  detail::OutputFile file;
  bool open = true;
  std::uint64_t offset = 0;    // bytes written so far
  std::uint32_t data_crc = 0;  // running CRC of everything up to DataEnd

  std::vector<Schema> schemas;    // id = index + 1
  std::vector<Channel> channels;  // id = index + 1
  std::vector<bool> schema_written;
  std::vector<bool> channel_written;

  Bytes chunk;  // uncompressed records of the current chunk
  std::uint64_t chunk_start = 0, chunk_end = 0;
  bool chunk_has_messages = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index;

  Statistics stats;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
  std::vector<MetadataIndex> metadata_indexes;

  Impl(const std::string& path, const WriterOptions& o) : options(o), file(path) {}

  void emit(ByteSpan bytes, bool data_section = true) {
    file.write(bytes);
    if (data_section) data_crc = crc32_update(data_crc, bytes);
    offset += bytes.size();
  }

  void put_definitions_into_chunk(std::uint16_t channel_id) {
    const Channel& c = channels[channel_id - 1u];
    if (c.schema_id != 0 && !schema_written[c.schema_id - 1u]) {
      append_record(chunk, schemas[c.schema_id - 1u]);
      schema_written[c.schema_id - 1u] = true;
    }
    append_record(chunk, c);
    channel_written[channel_id - 1u] = true;
  }

  void write_chunk() {
    if (chunk.empty()) return;
    Chunk rec;
    rec.message_start_time = chunk_has_messages ? chunk_start : 0;
    rec.message_end_time = chunk_has_messages ? chunk_end : 0;
    rec.uncompressed_size = chunk.size();
    rec.uncompressed_crc = crc32(chunk);
    rec.compression = compression_name(options.compression);
    rec.records = options.compression == Compression::Zstd ? zstd_compress(chunk, options.zstd_level) : chunk;

    Bytes out;
    append_record(out, rec);
    ChunkIndex ci;
    ci.message_start_time = rec.message_start_time;
    ci.message_end_time = rec.message_end_time;
    ci.chunk_start_offset = offset;
    ci.chunk_length = out.size();
    ci.compression = rec.compression;
    ci.compressed_size = rec.records.size();
    ci.uncompressed_size = rec.uncompressed_size;
    for (auto& [channel, entries] : chunk_index) {
      std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      ci.message_index_offsets[channel] = offset + out.size();
      append_record(out, MessageIndex{channel, entries});
    }
    ci.message_index_length = offset + out.size() - ci.chunk_start_offset - ci.chunk_length;
    emit(out);
    if (options.fsync_chunks) file.sync();

    chunk_indexes.push_back(std::move(ci));
    ++stats.chunk_count;
    chunk.clear();
    chunk_index.clear();
    chunk_has_messages = false;
  }

  // Summary section: groups of one opcode each, then one SummaryOffset per group.
  void write_summary() {
    const std::uint64_t summary_start = offset;
    Bytes summary;
    std::vector<SummaryOffset> groups;
    auto group = [&](std::uint8_t opcode, auto&& fill) {
      const std::size_t begin = summary.size();
      fill();
      if (summary.size() > begin) groups.push_back({opcode, summary_start + begin, summary.size() - begin});
    };
    group(0x03, [&] {
      for (const auto& s : schemas) append_record(summary, s);
    });
    group(0x04, [&] {
      for (const auto& c : channels) append_record(summary, c);
    });
    group(0x0B, [&] { append_record(summary, stats); });
    group(0x08, [&] {
      for (const auto& ci : chunk_indexes) append_record(summary, ci);
    });
    group(0x0A, [&] {
      for (const auto& ai : attachment_indexes) append_record(summary, ai);
    });
    group(0x0D, [&] {
      for (const auto& mi : metadata_indexes) append_record(summary, mi);
    });
    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& g : groups) append_record(summary, g);

    Footer footer{summary_start, summary_offset_start, 0};
    Bytes tail;
    append_record(tail, footer);
    // The summary CRC covers the summary and summary offset sections and the footer up to (and
    // including) summary_offset_start: 1 + 8 + 8 + 8 bytes of the footer record.
    std::uint32_t crc = crc32(summary);
    crc = crc32_update(crc, ByteSpan(tail.data(), 25));
    tail.clear();
    footer.summary_crc = crc;
    append_record(tail, footer);
    tail.insert(tail.end(), kMagic.begin(), kMagic.end());
    emit(summary, false);
    emit(tail, false);
  }
};

Writer::Writer(const std::string& path, const WriterOptions& options) : impl_(std::make_unique<Impl>(path, options)) {
  if (options.zstd_level < 1 || options.zstd_level > 19) throw std::invalid_argument("zstd level must be 1..19");
  Bytes head(kMagic.begin(), kMagic.end());
  append_record(head, Header{options.profile, options.library});
  impl_->emit(head);
  if (options.fsync_chunks) impl_->file.sync();
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {  // a destructor cannot report; call close() to see errors
  }
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, ByteSpan data) {
  auto& s = impl_->schemas;
  for (const auto& existing : s) {
    if (existing.name == name && existing.encoding == encoding &&
        std::equal(existing.data.begin(), existing.data.end(), data.begin(), data.end())) {
      return existing.id;
    }
  }
  if (s.size() >= 0xFFFF) throw std::length_error("too many schemas for one MCAP file");
  s.push_back(Schema{static_cast<std::uint16_t>(s.size() + 1), name, encoding, Bytes(data.begin(), data.end())});
  impl_->schema_written.push_back(false);
  ++impl_->stats.schema_count;
  return s.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding, const KeyValues& metadata) {
  if (schema_id > impl_->schemas.size()) throw std::invalid_argument("unknown schema id " + std::to_string(schema_id));
  auto& c = impl_->channels;
  Channel candidate{0, schema_id, topic, message_encoding, metadata};
  for (const auto& existing : c) {
    candidate.id = existing.id;
    if (existing == candidate) return existing.id;
  }
  if (c.size() >= 0xFFFF) throw std::length_error("too many channels for one MCAP file");
  candidate.id = static_cast<std::uint16_t>(c.size() + 1);
  c.push_back(std::move(candidate));
  impl_->channel_written.push_back(false);
  ++impl_->stats.channel_count;
  return c.back().id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
                   ByteSpan data) {
  Impl& m = *impl_;
  if (!m.open) throw std::logic_error("MCAP writer already closed");
  if (channel_id == 0 || channel_id > m.channels.size()) {
    throw std::invalid_argument("unknown channel id " + std::to_string(channel_id));
  }
  if (!m.channel_written[channel_id - 1u]) m.put_definitions_into_chunk(channel_id);

  m.chunk_index[channel_id].emplace_back(log_time, m.chunk.size());
  Bytes& out = m.chunk;
  codec::put_u8(out, 0x05);
  codec::put_u64(out, 2 + 4 + 8 + 8 + data.size());
  codec::put_u16(out, channel_id);
  codec::put_u32(out, sequence);
  codec::put_u64(out, log_time);
  codec::put_u64(out, publish_time);
  codec::put_raw(out, data);

  if (!m.chunk_has_messages) {
    m.chunk_start = m.chunk_end = log_time;
    m.chunk_has_messages = true;
  }
  m.chunk_start = std::min(m.chunk_start, log_time);
  m.chunk_end = std::max(m.chunk_end, log_time);
  Statistics& st = m.stats;
  if (st.message_count == 0) st.message_start_time = st.message_end_time = log_time;
  st.message_start_time = std::min(st.message_start_time, log_time);
  st.message_end_time = std::max(st.message_end_time, log_time);
  ++st.message_count;
  ++st.channel_message_counts[channel_id];
  if (m.chunk.size() >= m.options.chunk_size_bytes) m.write_chunk();
}

void Writer::add_metadata(const Metadata& metadata) {
  Impl& m = *impl_;
  if (!m.open) throw std::logic_error("MCAP writer already closed");
  Bytes rec;
  append_record(rec, metadata);
  m.metadata_indexes.push_back({m.offset, rec.size(), metadata.name});
  m.emit(rec);
  ++m.stats.metadata_count;
}

void Writer::add_attachment(const Attachment& attachment) {
  Impl& m = *impl_;
  if (!m.open) throw std::logic_error("MCAP writer already closed");
  Attachment a = attachment;
  a.crc = crc32(attachment_crc_input(a));
  Bytes rec;
  append_record(rec, a);
  m.attachment_indexes.push_back(
      {m.offset, rec.size(), a.log_time, a.create_time, a.data.size(), a.name, a.media_type});
  m.emit(rec);
  ++m.stats.attachment_count;
}

void Writer::flush_chunk() {
  if (impl_->open) impl_->write_chunk();
}

void Writer::close() {
  Impl& m = *impl_;
  if (!m.open) return;
  m.open = false;
  m.write_chunk();
  // Channels without messages still belong in the data section (the summary copies them).
  Bytes rest;
  for (std::size_t i = 0; i < m.channels.size(); ++i) {
    if (m.channel_written[i]) continue;
    const std::uint16_t sid = m.channels[i].schema_id;
    if (sid != 0 && !m.schema_written[sid - 1u]) {
      append_record(rest, m.schemas[sid - 1u]);
      m.schema_written[sid - 1u] = true;
    }
    append_record(rest, m.channels[i]);
    m.channel_written[i] = true;
  }
  m.emit(rest);
  Bytes end;
  append_record(end, DataEnd{m.data_crc});
  m.emit(end, false);
  m.write_summary();
  m.file.sync();
  m.file.close();
}

bool Writer::is_open() const { return impl_->open; }
const Statistics& Writer::statistics() const { return impl_->stats; }
std::uint64_t Writer::bytes_written() const { return impl_->offset; }
std::uint64_t Writer::pending_chunk_bytes() const { return impl_->chunk.size(); }

}  // namespace flydar::mcap
