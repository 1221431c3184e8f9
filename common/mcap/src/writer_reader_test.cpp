#include <gtest/gtest.h>

#include <algorithm>

#include "codec.hpp"
#include "flydar/mcap/compression.hpp"
#include "flydar/mcap/reader.hpp"
#include "flydar/mcap/writer.hpp"
#include "test_util.hpp"

namespace flydar::mcap {
namespace {

using test::read_all;
using test::temp_path;
using test::write_sample_file;

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, EveryMessageComesBackInOrderWithItsChannelAndSchema) {
  const std::string path = temp_path("rt.mcap");
  WriterOptions o;
  o.compression = GetParam();
  const auto written = write_sample_file(path, 300, o);
  Reader r(path);
  EXPECT_TRUE(r.indexed());
  EXPECT_TRUE(r.complete());
  EXPECT_TRUE(r.problems().empty()) << r.problems().front();
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), written.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].message, written[i].message) << i;
    EXPECT_EQ(got[i].channel->topic, written[i].topic);
    ASSERT_NE(got[i].schema, nullptr);
    EXPECT_EQ(got[i].schema->name, "flydar::msg::Test");
    EXPECT_EQ(got[i].schema->encoding, "omgidl");
  }
  EXPECT_GT(r.chunk_indexes().size(), 10u);
  for (const auto& ci : r.chunk_indexes()) EXPECT_EQ(ci.compression, compression_name(GetParam()));
  EXPECT_TRUE(r.verify().empty()) << r.verify().front();
}

TEST_P(RoundTrip, ScanAndIndexAgree) {
  const std::string path = temp_path("scan.mcap");
  WriterOptions o;
  o.compression = GetParam();
  write_sample_file(path, 200, o);
  Reader indexed(path);
  ReaderOptions so;
  so.force_scan = true;
  Reader scanned(path, so);
  EXPECT_FALSE(scanned.indexed());
  EXPECT_TRUE(scanned.problems().empty()) << scanned.problems().front();
  EXPECT_EQ(indexed.statistics(), scanned.statistics());
  EXPECT_EQ(indexed.channels(), scanned.channels());
  EXPECT_EQ(indexed.schemas(), scanned.schemas());
  const MessageFilter f{{"flydar/b"}, 1'050'000'000ull, 1'120'000'001ull};
  const auto a = read_all(indexed, f);
  const auto b = read_all(scanned, f);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 71u);  // messages 50..120 of flydar/b
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].message, b[i].message);
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip, ::testing::Values(Compression::None, Compression::Zstd),
                         [](const auto& param_info) {
                           return param_info.param == Compression::Zstd ? "zstd" : "none";
                         });

TEST(Writer, StatisticsAndSummaryDescribeTheFile) {
  const std::string path = temp_path("stats.mcap");
  write_sample_file(path, 100);
  Reader r(path);
  const Statistics& s = r.statistics();
  EXPECT_EQ(s.message_count, 200u);
  EXPECT_EQ(s.schema_count, 1u);
  EXPECT_EQ(s.channel_count, 2u);
  EXPECT_EQ(s.chunk_count, r.chunk_indexes().size());
  EXPECT_EQ(s.message_start_time, 1'000'000'000ull);
  EXPECT_EQ(s.message_end_time, 1'000'000'000ull + 99'000'000ull + 1);
  EXPECT_EQ(s.channel_message_counts.at(1), 100u);
  EXPECT_EQ(s.channel_message_counts.at(2), 100u);
  ASSERT_NE(r.channel_by_topic("flydar/b"), nullptr);
  EXPECT_EQ(r.channel_by_topic("flydar/b")->metadata.at("k"), "v");
  EXPECT_EQ(r.channel_by_topic("flydar/none"), nullptr);
  for (const auto& ci : r.chunk_indexes()) {
    EXPECT_LE(ci.message_start_time, ci.message_end_time);
    EXPECT_FALSE(ci.message_index_offsets.empty());
  }
}

TEST(Writer, FileEndsWithFooterAndMagicAndSummaryOffsetsPointAtGroups) {
  const std::string path = temp_path("layout.mcap");
  {
    Writer w(path);
    const auto s = w.add_schema("S", "omgidl", Bytes{'x'});
    const auto c = w.add_channel(s, "t", "cdr");
    w.write(c, 0, 5, 5, Bytes{1, 2, 3});
    w.add_metadata({"m", {{"a", "b"}}});
    w.add_attachment({1, 2, "f.txt", "text/plain", Bytes{'h', 'i'}, 0});
    w.close();
  }
  const Bytes f = test::read_file(path);
  ASSERT_GT(f.size(), 16u);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), f.begin()));
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), f.end() - 8));
  const std::size_t footer = f.size() - 8 - 29;
  ASSERT_EQ(f[footer], 0x02);
  const std::uint64_t summary_start = codec::get_u64(f.data() + footer + 9);
  const std::uint64_t summary_offset_start = codec::get_u64(f.data() + footer + 17);
  ASSERT_LT(summary_start, summary_offset_start);
  // Data End right before the summary.
  EXPECT_EQ(f[summary_start - 13], 0x0F);
  // Each Summary Offset names a group whose first record has its opcode.
  std::set<std::uint8_t> groups;
  for (std::size_t p = summary_offset_start; p < footer;) {
    ASSERT_EQ(f[p], 0x0E);
    const auto so = std::get<SummaryOffset>(parse_record(0x0E, ByteSpan(f).subspan(p + 9, 17)));
    EXPECT_EQ(f[so.group_start], so.group_opcode);
    groups.insert(so.group_opcode);
    p += 9 + 17;
  }
  EXPECT_EQ(groups, (std::set<std::uint8_t>{0x03, 0x04, 0x08, 0x0A, 0x0B, 0x0D}));
}

TEST(Writer, MetadataAndAttachmentsRoundTrip) {
  const std::string path = temp_path("meta.mcap");
  const Metadata m1{"flydar.recording", {{"host", "onboard"}, {"command_line", "flydar-record -o x.mcap"}}};
  const Metadata m2{"flydar.counters", {{"flydar/imu.dropped", "0"}}};
  Attachment a{7, 8, "calib.yaml", "application/yaml", Bytes{'k', ':', ' ', '1'}, 0};
  {
    Writer w(path);
    w.add_metadata(m1);
    w.add_attachment(a);
    w.add_metadata(m2);
    w.close();
  }
  for (bool scan : {false, true}) {
    ReaderOptions o;
    o.force_scan = scan;
    Reader r(path, o);
    const auto md = r.metadata();
    ASSERT_EQ(md.size(), 2u);
    EXPECT_EQ(md[0], m1);
    EXPECT_EQ(md[1], m2);
    const auto at = r.attachments();
    ASSERT_EQ(at.size(), 1u);
    EXPECT_EQ(at[0].data, a.data);
    EXPECT_EQ(at[0].name, a.name);
    EXPECT_NE(at[0].crc, 0u);
    EXPECT_EQ(r.statistics().metadata_count, 2u);
    EXPECT_EQ(r.statistics().attachment_count, 1u);
    EXPECT_TRUE(read_all(r).empty());
  }
}

TEST(Writer, OutOfOrderLogTimesAreReadBackSorted) {
  const std::string path = temp_path("ooo.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 200;  // several chunks whose time ranges overlap
  {
    Writer w(path, o);
    const auto c = w.add_channel(0, "t", "cdr");
    const std::uint64_t times[] = {50, 10, 40, 20, 30, 5, 60, 15, 45, 25, 35, 55, 0, 65};
    std::uint32_t seq = 0;
    for (auto t : times) {
      w.write(c, seq, t, t, test::payload(seq, 30));
      ++seq;
    }
    w.close();
  }
  for (bool scan : {false, true}) {
    ReaderOptions ro;
    ro.force_scan = scan;
    Reader r(path, ro);
    const auto got = read_all(r);
    ASSERT_EQ(got.size(), 14u);
    for (std::size_t i = 1; i < got.size(); ++i) EXPECT_LE(got[i - 1].message.log_time, got[i].message.log_time);
    EXPECT_EQ(got.front().channel->schema_id, 0u);
    EXPECT_EQ(got.front().schema, nullptr);
  }
}

TEST(Writer, EqualTimesKeepFileOrder) {
  const std::string path = temp_path("ties.mcap");
  {
    Writer w(path);
    const auto a = w.add_channel(0, "a", "cdr");
    const auto b = w.add_channel(0, "b", "cdr");
    for (std::uint32_t i = 0; i < 10; ++i) w.write(i % 2 ? a : b, i, 100, 100, Bytes{static_cast<std::uint8_t>(i)});
    w.close();
  }
  Reader r(path);
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), 10u);
  for (std::uint32_t i = 0; i < 10; ++i) EXPECT_EQ(got[i].message.sequence, i);
}

TEST(Writer, EmptyFileAndChannelsWithoutMessages) {
  const std::string path = temp_path("empty.mcap");
  {
    Writer w(path);
    const auto s = w.add_schema("S", "omgidl", Bytes{'x'});
    w.add_channel(s, "flydar/never", "cdr");
    w.close();
  }
  Reader r(path);
  EXPECT_TRUE(r.indexed());
  EXPECT_EQ(r.statistics().message_count, 0u);
  ASSERT_NE(r.channel_by_topic("flydar/never"), nullptr);
  EXPECT_TRUE(read_all(r).empty());
  ReaderOptions so;
  so.force_scan = true;
  Reader scanned(path, so);
  EXPECT_NE(scanned.channel_by_topic("flydar/never"), nullptr);  // also in the data section
  EXPECT_TRUE(scanned.problems().empty());
}

TEST(Writer, DeduplicatesSchemasAndChannelsAndRejectsUnknownIds) {
  const std::string path = temp_path("dedup.mcap");
  Writer w(path);
  const auto s1 = w.add_schema("S", "omgidl", Bytes{'x'});
  EXPECT_EQ(w.add_schema("S", "omgidl", Bytes{'x'}), s1);
  EXPECT_NE(w.add_schema("S", "omgidl", Bytes{'y'}), s1);
  const auto c1 = w.add_channel(s1, "t", "cdr");
  EXPECT_EQ(w.add_channel(s1, "t", "cdr"), c1);
  EXPECT_NE(w.add_channel(s1, "t", "cdr", {{"k", "v"}}), c1);
  EXPECT_THROW(w.add_channel(99, "t", "cdr"), std::invalid_argument);
  EXPECT_THROW(w.write(0, 0, 0, 0, Bytes{}), std::invalid_argument);
  EXPECT_THROW(w.write(77, 0, 0, 0, Bytes{}), std::invalid_argument);
  w.close();
  EXPECT_THROW(w.write(c1, 0, 0, 0, Bytes{}), std::logic_error);
}

TEST(Writer, FlushChunkWritesWhatIsPending) {
  const std::string path = temp_path("flush.mcap");
  Writer w(path);
  const auto c = w.add_channel(0, "t", "cdr");
  w.write(c, 0, 1, 1, Bytes{1});
  EXPECT_GT(w.pending_chunk_bytes(), 0u);
  const auto before = w.bytes_written();
  w.flush_chunk();
  EXPECT_EQ(w.pending_chunk_bytes(), 0u);
  EXPECT_GT(w.bytes_written(), before);
  EXPECT_EQ(w.statistics().chunk_count, 1u);
  w.close();
}

TEST(Writer, UnwritablePathIsAClearError) {
  try {
    Writer w("/nonexistent-dir/x.mcap");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.mcap"), std::string::npos);
  }
}

TEST(Compression, CrcOfKnownInputAndZstdRoundTrip) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(ByteSpan(reinterpret_cast<const std::uint8_t*>(s.data()), s.size())), 0xCBF43926u);
  const Bytes data = test::payload(3, 5000);
  const Bytes z = zstd_compress(data, 3);
  EXPECT_EQ(zstd_decompress(z, data.size(), 1 << 20), data);
  EXPECT_THROW(zstd_decompress(z, data.size() + 1, 1 << 20), FormatError);
  EXPECT_THROW(zstd_decompress(z, data.size(), 100), FormatError);
  EXPECT_THROW(zstd_decompress(Bytes{1, 2, 3, 4, 5, 6}, 10, 1 << 20), FormatError);
}

}  // namespace
}  // namespace flydar::mcap
