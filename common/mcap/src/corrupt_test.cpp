// The reader on damaged input: truncated (unfinished) files, flipped bytes, wrong CRCs, files that
// are not MCAP. It must give clear errors or skip what it cannot trust, never crash or hang.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "codec.hpp"
#include "flydar/mcap/reader.hpp"
#include "reader_fuzz.hpp"
#include "test_util.hpp"

namespace flydar::mcap {
namespace {

using test::read_all;
using test::read_file;
using test::temp_path;
using test::write_file;

TEST(Corrupt, EveryTruncationKeepsTheCompleteChunks) {
  const std::string path = temp_path("full.mcap");
  const auto written = test::write_sample_file(path, 60);
  const Bytes full = read_file(path);
  Reader whole(path);
  const auto& chunks = whole.chunk_indexes();
  ASSERT_GT(chunks.size(), 3u);
  const std::string cut = temp_path("cut.mcap");
  const std::size_t header_end = 8 + 9 + static_cast<std::size_t>(codec::get_u64(full.data() + 9));
  for (std::size_t n = 0; n <= full.size(); n += (n < 64 || n + 64 > full.size()) ? 1 : 13) {
    write_file(cut, ByteSpan(full).first(n));
    if (n < header_end) {
      EXPECT_THROW(Reader r(cut), FormatError) << n;
      continue;
    }
    Reader r(cut);
    const auto got = read_all(r);
    // Chunks hold consecutive stretches of the (time-ordered) messages: those of the chunks that
    // end before the cut are exactly the messages up to the last complete chunk's end time.
    std::size_t complete_chunks = 0;
    for (const auto& ci : chunks) complete_chunks += ci.chunk_start_offset + ci.chunk_length <= n ? 1 : 0;
    std::size_t expected = 0;
    if (complete_chunks > 0) {
      const std::uint64_t last_end = chunks[complete_chunks - 1].message_end_time;
      for (const auto& w : written) expected += w.message.log_time <= last_end ? 1 : 0;
    }
    ASSERT_EQ(got.size(), expected) << "cut at " << n;
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].message, written[i].message) << "cut " << n;
    if (n < full.size()) {
      EXPECT_FALSE(r.complete()) << n;
      EXPECT_FALSE(r.problems().empty()) << n;
    }
  }
}

TEST(Corrupt, FlippedBitsNeverCrashAndNeverInventMessages) {
  const std::string path = temp_path("src.mcap");
  const auto written = test::write_sample_file(path, 40);
  std::set<std::pair<std::uint64_t, Bytes>> originals;
  for (const auto& w : written) originals.insert({w.message.log_time, w.message.data});
  const Bytes full = read_file(path);
  const std::string bad = temp_path("bad.mcap");
  std::mt19937 rng(12345);
  int refused = 0, yielded = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Bytes b = full;
    const int flips = 1 + trial % 4;
    for (int k = 0; k < flips; ++k) {
      std::uniform_int_distribution<std::size_t> pos(0, b.size() - 1);
      b[pos(rng)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    }
    (void)read_everything(b);  // in memory, both ways: what the fuzz target does
    write_file(bad, b);
    try {
      Reader r(bad);
      auto cursor = r.messages();
      MessageView v;
      while (cursor.next(v)) {
        // CRCs cover every message byte: whatever comes out was written.
        ASSERT_TRUE(originals.count({v.message.log_time, v.message.data})) << "trial " << trial;
        ++yielded;
      }
    } catch (const FormatError&) {
      ++refused;  // the flip hit the magic or the Header
    }
  }
  EXPECT_GT(yielded, 0);
  EXPECT_LT(refused, 300);
}

TEST(Corrupt, RandomLengthsAndGarbageNeverCrashOrHang) {
  std::mt19937 rng(777);
  std::uint64_t total = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Bytes b(kMagic.begin(), kMagic.end());
    append_record(b, Header{"", "x"});
    const std::size_t n = rng() % 400;
    for (std::size_t i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(rng() % (trial % 2 ? 16 : 256)));
    if (trial % 3 == 0) b.insert(b.end(), kMagic.begin(), kMagic.end());
    total += read_everything(b);
  }
  EXPECT_GT(total, 0u);
}

TEST(Corrupt, AChunkWithABadCrcIsSkippedAndReported) {
  const std::string path = temp_path("crc.mcap");
  WriterOptions o;
  o.compression = Compression::None;  // so a flipped byte lands in the records, not in a zstd frame
  const auto written = test::write_sample_file(path, 60, o);
  Bytes f = read_file(path);
  Reader r0(path);
  const auto ci = r0.chunk_indexes().at(2);
  f[ci.chunk_start_offset + ci.chunk_length - 5] ^= 0x40;  // inside a message payload of chunk 2
  const std::string bad = temp_path("bad.mcap");
  write_file(bad, f);

  Reader r(bad);
  EXPECT_TRUE(r.indexed());
  const auto got = read_all(r);
  ASSERT_EQ(r.problems().size(), 1u);
  EXPECT_NE(r.problems()[0].find("CRC"), std::string::npos) << r.problems()[0];
  std::size_t in_chunk = 0;
  for (const auto& w : written) {
    in_chunk += w.message.log_time >= ci.message_start_time && w.message.log_time <= ci.message_end_time ? 1 : 0;
  }
  EXPECT_GT(in_chunk, 0u);
  EXPECT_EQ(got.size(), written.size() - in_chunk);
  EXPECT_FALSE(r.verify().empty());

  ReaderOptions strict;
  strict.tolerate_bad_chunks = false;
  Reader rs(bad, strict);
  EXPECT_THROW(read_all(rs), FormatError);
}

TEST(Corrupt, ABadSummaryCrcFallsBackToTheScan) {
  const std::string path = temp_path("sum.mcap");
  const auto written = test::write_sample_file(path, 30);
  Bytes f = read_file(path);
  f[f.size() - 8 - 29 - 3] ^= 0x01;  // last byte of the summary offset section
  const std::string bad = temp_path("bad.mcap");
  write_file(bad, f);
  Reader r(bad);
  EXPECT_FALSE(r.indexed());
  EXPECT_TRUE(r.complete());
  ASSERT_FALSE(r.problems().empty());
  EXPECT_NE(r.problems()[0].find("summary CRC"), std::string::npos) << r.problems()[0];
  EXPECT_EQ(read_all(r).size(), written.size());
}

TEST(Corrupt, ADataSectionCrcMismatchIsFoundByVerify) {
  const std::string path = temp_path("data.mcap");
  test::write_sample_file(path, 30);
  Bytes f = read_file(path);
  // Flip a byte of the Header's library string: covered by the data CRC only.
  f[8 + 9 + 4 + 4 + 2] ^= 0x20;  // magic, prefix, empty profile, library length, 3rd letter
  const std::string bad = temp_path("bad.mcap");
  write_file(bad, f);
  Reader r(bad);
  EXPECT_TRUE(r.indexed());
  const auto problems = r.verify();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("data section CRC"), std::string::npos) << problems[0];
}

TEST(Corrupt, NotMcapIsAClearError) {
  const std::string bad = temp_path("text.mcap");
  const std::string text = "this is not an MCAP file at all, just some text that is long enough";
  write_file(bad, ByteSpan(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  try {
    Reader r(bad);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos);
  }
  EXPECT_THROW(Reader r(temp_path("missing.mcap")), std::runtime_error);
  Bytes only_magic(kMagic.begin(), kMagic.end());
  write_file(bad, only_magic);
  EXPECT_THROW(Reader r(bad), FormatError);
}

TEST(Corrupt, HugeClaimedSizesAreRejectedWithoutAllocating) {
  const std::string bad = temp_path("huge.mcap");
  Bytes b(kMagic.begin(), kMagic.end());
  append_record(b, Header{"", "x"});
  Chunk c;
  c.uncompressed_size = 1ull << 40;  // 1 TiB
  c.compression = "zstd";
  c.records = Bytes{0x28, 0xB5, 0x2F, 0xFD, 0, 0, 0, 0};
  append_record(b, c);
  write_file(bad, b);
  Reader r(bad);
  EXPECT_TRUE(read_all(r).empty());
  bool found = false;
  for (const auto& p : r.problems()) found = found || p.find("limit") != std::string::npos;
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace flydar::mcap
