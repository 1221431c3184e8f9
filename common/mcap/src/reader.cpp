#include "flydar/mcap/reader.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <set>

#include "codec.hpp"
#include "file.hpp"
#include "flydar/mcap/compression.hpp"

namespace flydar::mcap {
namespace {

constexpr std::uint64_t kFooterAndMagicBytes = kRecordPrefixBytes + 20 + kMagic.size();
constexpr std::uint64_t kDataEndBytes = kRecordPrefixBytes + 4;

std::string at(std::uint64_t offset) { return " at offset " + std::to_string(offset); }

// A stretch of the data section holding messages: one Chunk record, or a run of records outside
// chunks (files of writers that do not chunk).
struct Region {
  bool is_chunk = true;
  std::uint64_t offset = 0;      // file offset of the first record
  std::uint64_t length = 0;      // bytes, prefixes included
  std::uint64_t start_time = 0;  // earliest log_time
  std::uint64_t end_time = 0;
  std::set<std::uint16_t> channels;  // channels with messages here (empty: unknown)
  std::optional<ChunkIndex> index;   // the summary's chunk index (indexed files)
  bool bad = false;                  // failed in the scan: skipped
};

// Calls fn(opcode, content, offset_in_buffer) for each record of a buffer of records (a
// decompressed chunk, a summary). Throws FormatError for a record running past the buffer.
void for_each_record(ByteSpan buf, const std::string& where,
                     const std::function<void(std::uint8_t, ByteSpan, std::uint64_t)>& fn) {
  std::uint64_t pos = 0;
  while (pos < buf.size()) {
    if (buf.size() - pos < kRecordPrefixBytes) {
      throw FormatError(where + ": " + std::to_string(buf.size() - pos) + " stray bytes" + at(pos));
    }
    const std::uint8_t op = buf[pos];
    const std::uint64_t len = codec::get_u64(buf.data() + pos + 1);
    if (len > buf.size() - pos - kRecordPrefixBytes) {
      throw FormatError(where + ": " + opcode_name(op) + " record" + at(pos) + " claims " + std::to_string(len) +
                        " bytes, only " + std::to_string(buf.size() - pos - kRecordPrefixBytes) + " remain");
    }
    fn(op, buf.subspan(pos + kRecordPrefixBytes, len), pos);
    pos += kRecordPrefixBytes + len;
  }
}

Bytes decode_chunk(const Chunk& c, const ReaderOptions& o) {
  Bytes out;
  if (c.compression.empty()) {
    if (c.uncompressed_size != c.records.size()) {
      throw FormatError("uncompressed chunk holds " + std::to_string(c.records.size()) + " bytes but says " +
                        std::to_string(c.uncompressed_size));
    }
    out.assign(c.records.begin(), c.records.end());
  } else if (c.compression == "zstd") {
    out = zstd_decompress(c.records, c.uncompressed_size, o.max_record_bytes);
  } else {
    throw FormatError("unsupported chunk compression '" + c.compression + "' (this reader has zstd only)");
  }
  if (o.validate_crcs && c.uncompressed_crc != 0 && crc32(out) != c.uncompressed_crc) {
    throw FormatError("chunk CRC mismatch (stored " + std::to_string(c.uncompressed_crc) + ", computed " +
                      std::to_string(crc32(out)) + ")");
  }
  return out;
}

Message parse_message_record(ByteSpan content) { return std::get<Message>(parse_record(0x05, content)); }

// What the reader knows of a file: from the summary, or gathered by a linear scan.
struct Contents {
  std::vector<Region> regions;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  Statistics stats;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
};

// What a linear scan of the data section finds.
struct ScanResult : Contents {
  std::vector<std::string> problems;
  bool reached_data_end = false;
};

}  // namespace

struct Reader::Impl : Contents {
  detail::InputFile file;
  ReaderOptions options;
  Header header;
  std::uint64_t header_end = 0;
  bool indexed = false;
  bool complete = false;
  mutable std::vector<std::string> problems;

  Impl(const std::string& path, const ReaderOptions& o) : file(path), options(o) {}
  Impl(Bytes data, const ReaderOptions& o, const std::string& name) : file(std::move(data), name), options(o) {}

  // Reads one record's prefix and content at `pos`; throws FormatError if it is not all there.
  std::pair<std::uint8_t, Bytes> read_record(std::uint64_t pos) const {
    const Bytes prefix = file.read(pos, kRecordPrefixBytes);
    const std::uint64_t len = codec::get_u64(prefix.data() + 1);
    if (len > options.max_record_bytes) {
      throw FormatError(opcode_name(prefix[0]) + " record" + at(pos) + " claims " + std::to_string(len) +
                        " bytes, more than the limit of " + std::to_string(options.max_record_bytes));
    }
    return {prefix[0], file.read(pos + kRecordPrefixBytes, len)};
  }

  void open() {
    if (file.size() < kMagic.size() || file.read(0, kMagic.size()) != Bytes(kMagic.begin(), kMagic.end())) {
      throw FormatError(file.path() + " is not an MCAP file (no leading magic bytes)");
    }
    if (file.size() < kMagic.size() + kRecordPrefixBytes)
      throw FormatError(file.path() + ": file ends before its Header");
    auto [op, content] = read_record(kMagic.size());
    if (op != 0x01) throw FormatError(file.path() + ": first record is " + opcode_name(op) + ", not a Header");
    header = std::get<Header>(parse_record(op, content));
    header_end = kMagic.size() + kRecordPrefixBytes + content.size();
    complete = has_footer();
    if (!options.force_scan) {
      try {
        load_summary();
        indexed = true;
        return;
      } catch (const FormatError& e) {
        problems.push_back(std::string("summary not used: ") + e.what() + "; scanning the data section");
      }
    }
    ScanResult s = scan();
    static_cast<Contents&>(*this) = std::move(static_cast<Contents&>(s));
    problems.insert(problems.end(), s.problems.begin(), s.problems.end());
  }

  bool has_footer() const {
    if (file.size() < header_end + kFooterAndMagicBytes) return false;
    const Bytes tail = file.read(file.size() - kFooterAndMagicBytes, kFooterAndMagicBytes);
    return tail[0] == 0x02 && codec::get_u64(tail.data() + 1) == 20 &&
           std::equal(kMagic.begin(), kMagic.end(), tail.end() - static_cast<std::ptrdiff_t>(kMagic.size()));
  }

  void load_summary() {
    if (!complete) throw FormatError("no Footer and trailing magic (unfinished file)");
    const std::uint64_t footer_at = file.size() - kFooterAndMagicBytes;
    const Bytes footer_bytes = file.read(footer_at, kRecordPrefixBytes + 20);
    const Footer footer = std::get<Footer>(parse_record(0x02, ByteSpan(footer_bytes).subspan(kRecordPrefixBytes)));
    if (footer.summary_start == 0) throw FormatError("the file has no summary section");
    if (footer.summary_start < header_end + kDataEndBytes || footer.summary_start > footer_at) {
      throw FormatError("summary_start " + std::to_string(footer.summary_start) + " lies outside the file's data");
    }
    if (footer.summary_offset_start != 0 &&
        (footer.summary_offset_start < footer.summary_start || footer.summary_offset_start > footer_at)) {
      throw FormatError("summary_offset_start " + std::to_string(footer.summary_offset_start) +
                        " lies outside the summary");
    }
    const std::uint64_t len = footer_at - footer.summary_start;
    if (len > options.max_record_bytes) throw FormatError("summary section larger than the record limit");
    const Bytes summary = file.read(footer.summary_start, len);
    if (options.validate_crcs && footer.summary_crc != 0) {
      std::uint32_t crc = crc32(summary);
      crc = crc32_update(crc, ByteSpan(footer_bytes.data(), 25));
      if (crc != footer.summary_crc) throw FormatError("summary CRC mismatch");
    }
    const Bytes data_end = file.read(footer.summary_start - kDataEndBytes, kDataEndBytes);
    if (data_end[0] != 0x0F || codec::get_u64(data_end.data() + 1) != 4) {
      problems.push_back("no DataEnd record right before the summary" + at(footer.summary_start));
    }
    bool have_stats = false;
    for_each_record(summary, "summary", [&](std::uint8_t op, ByteSpan content, std::uint64_t) {
      switch (op) {
        case 0x03: {
          Schema s = std::get<Schema>(parse_record(op, content));
          if (s.id != 0) schemas.insert_or_assign(s.id, std::move(s));
          break;
        }
        case 0x04: {
          Channel c = std::get<Channel>(parse_record(op, content));
          channels.insert_or_assign(c.id, std::move(c));
          break;
        }
        case 0x08:
          chunk_indexes.push_back(std::get<ChunkIndex>(parse_record(op, content)));
          break;
        case 0x0A:
          attachment_indexes.push_back(std::get<AttachmentIndex>(parse_record(op, content)));
          break;
        case 0x0B:
          stats = std::get<Statistics>(parse_record(op, content));
          have_stats = true;
          break;
        case 0x0D:
          metadata_indexes.push_back(std::get<MetadataIndex>(parse_record(op, content)));
          break;
        case 0x0E:
          (void)parse_record(op, content);
          break;
        case 0x01:
        case 0x02:
        case 0x05:
        case 0x06:
        case 0x07:
        case 0x09:
        case 0x0C:
        case 0x0F:
          throw FormatError(opcode_name(op) + " record is not allowed in the summary section");
        default:
          break;  // unknown (extension) records are skipped
      }
    });
    const std::uint64_t data_limit = footer.summary_start - kDataEndBytes;
    for (const auto& ci : chunk_indexes) {
      if (ci.chunk_start_offset < header_end || ci.chunk_length < kRecordPrefixBytes ||
          ci.chunk_start_offset > data_limit || ci.chunk_length > data_limit - ci.chunk_start_offset) {
        throw FormatError("chunk index points outside the data section" + at(ci.chunk_start_offset));
      }
      for (const auto& [channel, off] : ci.message_index_offsets) {
        if (!channels.count(channel))
          throw FormatError("chunk index names channel " + std::to_string(channel) + " the summary lacks");
        (void)off;
      }
      Region r;
      r.offset = ci.chunk_start_offset;
      r.length = ci.chunk_length;
      r.start_time = ci.message_start_time;
      r.end_time = ci.message_end_time;
      for (const auto& [channel, off] : ci.message_index_offsets) r.channels.insert(channel);
      r.index = ci;
      regions.push_back(std::move(r));
    }
    if (!have_stats) {
      stats = Statistics{};
      stats.schema_count = static_cast<std::uint16_t>(schemas.size());
      stats.channel_count = static_cast<std::uint32_t>(channels.size());
      stats.chunk_count = static_cast<std::uint32_t>(chunk_indexes.size());
      stats.metadata_count = static_cast<std::uint32_t>(metadata_indexes.size());
      stats.attachment_count = static_cast<std::uint32_t>(attachment_indexes.size());
      for (const auto& r : regions) {
        if (stats.message_start_time == 0 || r.start_time < stats.message_start_time)
          stats.message_start_time = r.start_time;
        stats.message_end_time = std::max(stats.message_end_time, r.end_time);
      }
    }
    if (chunk_indexes.empty() && stats.message_count > 0) {
      throw FormatError("the summary indexes no chunk but counts " + std::to_string(stats.message_count) + " messages");
    }
  }

  void add_schema(ScanResult& s, Schema schema, std::uint64_t pos) const {
    if (schema.id == 0) return;
    auto [it, inserted] = s.schemas.emplace(schema.id, schema);
    if (!inserted && !(it->second == schema)) {
      s.problems.push_back("schema " + std::to_string(schema.id) + " redefined differently" + at(pos) +
                           "; kept the first");
    }
  }
  void add_channel(ScanResult& s, Channel channel, std::uint64_t pos) const {
    auto [it, inserted] = s.channels.emplace(channel.id, channel);
    if (!inserted && !(it->second == channel)) {
      s.problems.push_back("channel " + std::to_string(channel.id) + " redefined differently" + at(pos) +
                           "; kept the first");
    }
  }
  static void count_message(ScanResult& s, Region& region, const Message& m) {
    Statistics& st = s.stats;
    if (st.message_count == 0) st.message_start_time = st.message_end_time = m.log_time;
    st.message_start_time = std::min(st.message_start_time, m.log_time);
    st.message_end_time = std::max(st.message_end_time, m.log_time);
    ++st.message_count;
    ++st.channel_message_counts[m.channel_id];
    if (region.channels.empty() && region.start_time == 0 && region.end_time == 0) region.start_time = m.log_time;
    region.start_time = std::min(region.start_time, m.log_time);
    region.end_time = std::max(region.end_time, m.log_time);
    region.channels.insert(m.channel_id);
  }

  // Linear scan of the data section from the Header (see the header comment).
  ScanResult scan() const {
    ScanResult s;
    std::uint32_t crc = crc32(file.read(0, header_end));
    std::optional<Region> loose;  // the open run of records outside chunks
    auto close_loose = [&] {
      if (loose && !loose->channels.empty()) s.regions.push_back(*loose);
      loose.reset();
    };
    std::uint64_t pos = header_end;
    const std::uint64_t size = file.size();
    while (true) {
      if (pos == size) {
        s.problems.push_back("the file ends" + at(pos) + " without a DataEnd record (unfinished file)");
        break;
      }
      if (size - pos < kRecordPrefixBytes) {
        s.problems.push_back("the file ends inside a record prefix" + at(pos) +
                             " (unfinished file): " + std::to_string(size - pos) + " bytes ignored");
        break;
      }
      const Bytes prefix = file.read(pos, kRecordPrefixBytes);
      const std::uint8_t op = prefix[0];
      const std::uint64_t len = codec::get_u64(prefix.data() + 1);
      const std::uint64_t left = size - pos - kRecordPrefixBytes;
      if (len > left) {
        s.problems.push_back(opcode_name(op) + " record" + at(pos) + " claims " + std::to_string(len) +
                             " bytes, only " + std::to_string(left) +
                             " remain (unfinished file): the scan stops there");
        break;
      }
      if (len > options.max_record_bytes) {
        s.problems.push_back(opcode_name(op) + " record" + at(pos) + " is larger than the limit of " +
                             std::to_string(options.max_record_bytes) + " bytes: the scan stops there");
        break;
      }
      if (op == 0x0F) {
        const Bytes content = file.read(pos + kRecordPrefixBytes, len);
        const DataEnd de = std::get<DataEnd>(parse_record(op, content));
        if (options.validate_crcs && de.data_section_crc != 0 && de.data_section_crc != crc) {
          s.problems.push_back("data section CRC mismatch (stored " + std::to_string(de.data_section_crc) +
                               ", computed " + std::to_string(crc) + ")");
        }
        s.reached_data_end = true;
        break;
      }
      if (op == 0x02 || op == 0x01) {
        s.problems.push_back(opcode_name(op) + " record inside the data section" + at(pos) + ": the scan stops there");
        break;
      }
      const Bytes content = file.read(pos + kRecordPrefixBytes, len);
      crc = crc32_update(crc, prefix);
      crc = crc32_update(crc, content);
      const std::uint64_t record_length = kRecordPrefixBytes + len;
      try {
        switch (op) {
          case 0x06: {
            close_loose();
            Region region;
            region.offset = pos;
            region.length = record_length;
            ChunkIndex ci;
            ci.chunk_start_offset = pos;
            ci.chunk_length = record_length;
            try {
              const Chunk view = std::get<Chunk>(parse_record(op, content));
              ci.compression = view.compression;
              ci.compressed_size = view.records.size();
              ci.uncompressed_size = view.uncompressed_size;
              const Bytes records = decode_chunk(view, options);
              for_each_record(records, "chunk" + at(pos), [&](std::uint8_t iop, ByteSpan ic, std::uint64_t ipos) {
                if (iop == 0x03)
                  add_schema(s, std::get<Schema>(parse_record(iop, ic)), pos);
                else if (iop == 0x04)
                  add_channel(s, std::get<Channel>(parse_record(iop, ic)), pos);
                else if (iop == 0x05)
                  count_message(s, region, parse_message_record(ic));
                (void)ipos;
              });
            } catch (const FormatError& e) {
              region.bad = true;
              s.problems.push_back("chunk" + at(pos) + " skipped: " + e.what());
            }
            ci.message_start_time = region.start_time;
            ci.message_end_time = region.end_time;
            if (!region.bad) {
              s.chunk_indexes.push_back(ci);
              s.regions.push_back(std::move(region));
            }
            ++s.stats.chunk_count;
            break;
          }
          case 0x03:
            add_schema(s, std::get<Schema>(parse_record(op, content)), pos);
            break;
          case 0x04:
            add_channel(s, std::get<Channel>(parse_record(op, content)), pos);
            break;
          case 0x05: {
            if (!loose) {
              loose = Region{};
              loose->is_chunk = false;
              loose->offset = pos;
            }
            count_message(s, *loose, parse_message_record(content));
            loose->length = pos + record_length - loose->offset;
            break;
          }
          case 0x09: {
            const Attachment a = std::get<Attachment>(parse_record(op, content));
            s.attachment_indexes.push_back(
                {pos, record_length, a.log_time, a.create_time, a.data.size(), a.name, a.media_type});
            ++s.stats.attachment_count;
            break;
          }
          case 0x0C: {
            const Metadata m = std::get<Metadata>(parse_record(op, content));
            s.metadata_indexes.push_back({pos, record_length, m.name});
            ++s.stats.metadata_count;
            break;
          }
          default:
            break;  // MessageIndex (rebuilt as needed), unknown extension records
        }
      } catch (const FormatError& e) {
        s.problems.push_back(opcode_name(op) + " record" + at(pos) + " skipped: " + e.what());
      }
      pos += record_length;
    }
    close_loose();
    s.stats.schema_count = static_cast<std::uint16_t>(s.schemas.size());
    s.stats.channel_count = static_cast<std::uint32_t>(s.channels.size());
    return s;
  }

  // Messages of one region that pass the filter, in file order (or index order).
  std::vector<Message> load_region(const Region& r, const MessageFilter& f,
                                   const std::set<std::uint16_t>* wanted) const {
    std::vector<Message> out;
    auto keep = [&](std::uint16_t channel, std::uint64_t t) {
      return t >= f.start_time && t <= f.end_time && (!wanted || wanted->count(channel));
    };
    auto take_records = [&](ByteSpan buf, const std::string& where) {
      for_each_record(buf, where, [&](std::uint8_t op, ByteSpan c, std::uint64_t) {
        if (op != 0x05) return;
        Message m = parse_message_record(c);
        if (keep(m.channel_id, m.log_time)) out.push_back(std::move(m));
      });
    };
    if (!r.is_chunk) {
      take_records(file.read(r.offset, r.length), "records" + at(r.offset));
      return out;
    }
    auto [op, content] = read_record(r.offset);
    if (op != 0x06 || kRecordPrefixBytes + content.size() != r.length) {
      throw FormatError("no Chunk record of the indexed length" + at(r.offset));
    }
    const Bytes records = decode_chunk(std::get<Chunk>(parse_record(op, content)), options);
    if (!r.index || r.index->message_index_offsets.empty()) {
      take_records(records, "chunk" + at(r.offset));
      return out;
    }
    // Through the message indexes: only the wanted channels' records are parsed.
    std::vector<std::pair<std::uint64_t, std::uint64_t>> entries;
    for (const auto& [channel, off] : r.index->message_index_offsets) {
      if (wanted && !wanted->count(channel)) continue;
      auto [iop, icontent] = read_record(off);
      if (iop != 0x07) throw FormatError("no MessageIndex record" + at(off));
      const MessageIndex mi = std::get<MessageIndex>(parse_record(iop, icontent));
      if (mi.channel_id != channel) throw FormatError("MessageIndex" + at(off) + " is for another channel");
      for (const auto& e : mi.records) {
        if (e.first >= f.start_time && e.first <= f.end_time) entries.push_back(e);
      }
    }
    std::sort(entries.begin(), entries.end());
    for (const auto& [t, off] : entries) {
      if (off > records.size() || records.size() - off < kRecordPrefixBytes) {
        throw FormatError("message index offset " + std::to_string(off) + " outside the chunk" + at(r.offset));
      }
      const std::uint64_t len = codec::get_u64(records.data() + off + 1);
      if (records[off] != 0x05 || len > records.size() - off - kRecordPrefixBytes) {
        throw FormatError("message index offset " + std::to_string(off) + " is not a Message record" + at(r.offset));
      }
      Message m = parse_message_record(ByteSpan(records).subspan(off + kRecordPrefixBytes, len));
      if (m.log_time != t) throw FormatError("message index time disagrees with the message" + at(r.offset));
      if (keep(m.channel_id, m.log_time)) out.push_back(std::move(m));
    }
    return out;
  }
};

// ---- cursor ----

struct MessageCursor::Impl {
  struct Pending {
    std::uint64_t log_time;
    std::uint64_t order;
    Message message;
  };
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      return a.log_time != b.log_time ? a.log_time > b.log_time : a.order > b.order;
    }
  };
  const Reader::Impl* reader = nullptr;
  MessageFilter filter;
  std::optional<std::set<std::uint16_t>> wanted;
  std::vector<const Region*> regions;  // by start time
  std::size_t next_region = 0;
  std::priority_queue<Pending, std::vector<Pending>, Later> heap;
  std::uint64_t order = 0;
  std::set<std::uint16_t> unknown_channels;

  void load(const Region& r) {
    std::vector<Message> msgs;
    try {
      msgs = reader->load_region(r, filter, wanted ? &*wanted : nullptr);
    } catch (const FormatError& e) {
      if (!reader->options.tolerate_bad_chunks) throw;
      reader->problems.push_back(std::string(r.is_chunk ? "chunk" : "records") + at(r.offset) +
                                 " skipped: " + e.what());
      return;
    }
    for (auto& m : msgs) {
      if (!reader->channels.count(m.channel_id)) {
        if (unknown_channels.insert(m.channel_id).second) {
          reader->problems.push_back("messages on undefined channel " + std::to_string(m.channel_id) + " skipped");
        }
        continue;
      }
      const std::uint64_t t = m.log_time;
      heap.push(Pending{t, order++, std::move(m)});
    }
  }
};

MessageCursor::MessageCursor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MessageCursor::~MessageCursor() = default;
MessageCursor::MessageCursor(MessageCursor&&) noexcept = default;
MessageCursor& MessageCursor::operator=(MessageCursor&&) noexcept = default;

bool MessageCursor::next(MessageView& out) {
  Impl& c = *impl_;
  while (true) {
    while (c.next_region < c.regions.size() &&
           (c.heap.empty() || c.regions[c.next_region]->start_time <= c.heap.top().log_time)) {
      c.load(*c.regions[c.next_region++]);
    }
    if (c.heap.empty()) return false;
    // const_cast-free move out of the priority queue's top: copy, then pop.
    Impl::Pending top = c.heap.top();
    c.heap.pop();
    const Channel& ch = c.reader->channels.at(top.message.channel_id);
    out.channel = &ch;
    auto s = c.reader->schemas.find(ch.schema_id);
    out.schema = s == c.reader->schemas.end() ? nullptr : &s->second;
    out.message = std::move(top.message);
    return true;
  }
}

// ---- reader ----

Reader::Reader(const std::string& path, const ReaderOptions& options) : impl_(std::make_unique<Impl>(path, options)) {
  impl_->open();
}
Reader::Reader(Bytes data, const ReaderOptions& options, const std::string& name)
    : impl_(std::make_unique<Impl>(std::move(data), options, name)) {
  impl_->open();
}
Reader::~Reader() = default;

bool Reader::indexed() const { return impl_->indexed; }
bool Reader::complete() const { return impl_->complete; }
const std::vector<std::string>& Reader::problems() const { return impl_->problems; }
const Header& Reader::header() const { return impl_->header; }
const std::map<std::uint16_t, Schema>& Reader::schemas() const { return impl_->schemas; }
const std::map<std::uint16_t, Channel>& Reader::channels() const { return impl_->channels; }
const Statistics& Reader::statistics() const { return impl_->stats; }
const std::vector<ChunkIndex>& Reader::chunk_indexes() const { return impl_->chunk_indexes; }
const std::vector<MetadataIndex>& Reader::metadata_indexes() const { return impl_->metadata_indexes; }
const std::vector<AttachmentIndex>& Reader::attachment_indexes() const { return impl_->attachment_indexes; }

std::vector<Metadata> Reader::metadata() const {
  std::vector<Metadata> out;
  for (const auto& mi : impl_->metadata_indexes) {
    try {
      auto [op, content] = impl_->read_record(mi.offset);
      if (op != 0x0C) throw FormatError("no Metadata record" + at(mi.offset));
      out.push_back(std::get<Metadata>(parse_record(op, content)));
    } catch (const FormatError& e) {
      impl_->problems.push_back(std::string("metadata '") + mi.name + "' skipped: " + e.what());
    }
  }
  return out;
}

std::vector<Attachment> Reader::attachments() const {
  std::vector<Attachment> out;
  for (const auto& ai : impl_->attachment_indexes) {
    try {
      auto [op, content] = impl_->read_record(ai.offset);
      if (op != 0x09) throw FormatError("no Attachment record" + at(ai.offset));
      Attachment a = std::get<Attachment>(parse_record(op, content));
      if (impl_->options.validate_crcs && a.crc != 0 && crc32(attachment_crc_input(a)) != a.crc) {
        throw FormatError("attachment CRC mismatch");
      }
      out.push_back(std::move(a));
    } catch (const FormatError& e) {
      impl_->problems.push_back(std::string("attachment '") + ai.name + "' skipped: " + e.what());
    }
  }
  return out;
}

const Channel* Reader::channel_by_topic(const std::string& topic) const {
  for (const auto& [id, c] : impl_->channels) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

MessageCursor Reader::messages(const MessageFilter& filter) const {
  auto c = std::make_unique<MessageCursor::Impl>();
  c->reader = impl_.get();
  c->filter = filter;
  if (!filter.topics.empty()) {
    c->wanted.emplace();
    for (const auto& [id, ch] : impl_->channels) {
      if (std::find(filter.topics.begin(), filter.topics.end(), ch.topic) != filter.topics.end()) c->wanted->insert(id);
    }
  }
  for (const auto& r : impl_->regions) {
    if (r.bad) continue;
    if (r.end_time < filter.start_time || r.start_time > filter.end_time) continue;
    if (c->wanted && !r.channels.empty() && std::none_of(r.channels.begin(), r.channels.end(), [&](std::uint16_t id) {
          return c->wanted->count(id) > 0;
        })) {
      continue;
    }
    c->regions.push_back(&r);
  }
  std::stable_sort(c->regions.begin(), c->regions.end(), [](const Region* a, const Region* b) {
    return a->start_time != b->start_time ? a->start_time < b->start_time : a->offset < b->offset;
  });
  return MessageCursor(std::move(c));
}

std::vector<std::string> Reader::verify() const {
  ScanResult s = impl_->scan();
  std::vector<std::string> out = s.problems;
  if (impl_->indexed) {
    if (s.stats.message_count != impl_->stats.message_count) {
      out.push_back("the data section holds " + std::to_string(s.stats.message_count) + " messages, the summary says " +
                    std::to_string(impl_->stats.message_count));
    }
    if (s.stats.chunk_count != impl_->chunk_indexes.size()) {
      out.push_back("the data section holds " + std::to_string(s.stats.chunk_count) + " chunks, the summary indexes " +
                    std::to_string(impl_->chunk_indexes.size()));
    }
  }
  return out;
}

}  // namespace flydar::mcap
