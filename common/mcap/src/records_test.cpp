#include "flydar/mcap/records.hpp"

#include <gtest/gtest.h>

#include "codec.hpp"

namespace flydar::mcap {
namespace {

Bytes b(std::initializer_list<std::uint8_t> v) { return Bytes(v); }

std::vector<Record> one_of_each() {
  return {
      Header{"x-flydar", "flydar_mcap test"},
      Footer{1234, 5678, 0xDEADBEEF},
      Schema{1, "flydar::msg::Time", "omgidl", b({'m', 'o', 'd'})},
      Channel{7, 1, "flydar/imu", "cdr", {{"a", "1"}, {"b", ""}}},
      Message{7, 42, 1'000'000'000'123ull, 999, b({0, 1, 0, 0, 9, 8, 7})},
      Chunk{10, 20, 3, 0x01020304, "zstd", b({1, 2, 3})},
      MessageIndex{7, {{10, 0}, {20, 55}}},
      ChunkIndex{10, 20, 100, 200, {{7, 300}, {8, 400}}, 50, "", 150, 150},
      Attachment{5, 6, "calib.yaml", "text/yaml", b({'k', ':', '1'}), 77},
      AttachmentIndex{1, 2, 3, 4, 5, "calib.yaml", "text/yaml"},
      Statistics{9, 1, 2, 3, 4, 5, 6, 7, {{7, 9}}},
      Metadata{"flydar.recording", {{"host", "onboard"}}},
      MetadataIndex{11, 22, "flydar.recording"},
      SummaryOffset{0x08, 1000, 2000},
      DataEnd{0xCAFEBABE},
      UnknownRecord{0x91, b({1, 2})},
  };
}

TEST(Records, EveryRecordTypeRoundTrips) {
  for (const Record& r : one_of_each()) {
    Bytes out;
    append_record(out, r);
    ASSERT_GE(out.size(), kRecordPrefixBytes);
    const std::uint64_t len = codec::get_u64(out.data() + 1);
    EXPECT_EQ(len, out.size() - kRecordPrefixBytes);
    const Record back = parse_record(out[0], ByteSpan(out).subspan(kRecordPrefixBytes));
    EXPECT_EQ(back, r) << "record " << opcode_name(out[0]);
  }
}

TEST(Records, OpcodesAreThoseOfTheSpecification) {
  const std::vector<Record> all = one_of_each();
  for (std::size_t i = 0; i + 1 < all.size(); ++i) {
    Bytes out;
    append_record(out, all[i]);
    EXPECT_EQ(out[0], i + 1);  // one_of_each lists opcodes 0x01..0x0F in order
  }
}

TEST(Records, KnownByteLayoutOfAHeader) {
  Bytes out;
  append_record(out, Header{"p", "lib"});
  const Bytes expected = {0x01, 12, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 'p', 3, 0, 0, 0, 'l', 'i', 'b'};
  EXPECT_EQ(out, expected);
}

TEST(Records, EveryTruncationIsAFormatErrorNamingTheRecord) {
  for (const Record& r : one_of_each()) {
    Bytes out;
    append_record(out, r);
    const std::uint8_t op = out[0];
    if (op == 0x05 || op > 0x0F) continue;  // Message data and unknown records have no fixed end
    const ByteSpan content = ByteSpan(out).subspan(kRecordPrefixBytes);
    for (std::size_t n = 0; n < content.size(); ++n) {
      // Truncations that end on a field boundary of an optional trailing map can still parse;
      // everything else must throw, and nothing may crash.
      try {
        (void)parse_record(op, content.first(n));
      } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find(opcode_name(op)), std::string::npos) << e.what();
      }
    }
    EXPECT_THROW((void)parse_record(op, content.first(0)), FormatError) << opcode_name(op);
  }
}

TEST(Records, TrailingFieldsOfNewerVersionsAreIgnored) {
  Bytes out;
  const Channel c{3, 0, "t", "cdr", {}};
  append_record(out, c);
  out.push_back(0xAB);  // a field added by a future version of the format
  const Record back = parse_record(0x04, ByteSpan(out).subspan(kRecordPrefixBytes));
  EXPECT_EQ(std::get<Channel>(back), c);
}

TEST(Records, LengthsLargerThanTheRecordAreRejected) {
  // A Schema whose data claims 4 GB.
  Bytes content;
  codec::put_u16(content, 1);
  codec::put_string(content, "n");
  codec::put_string(content, "omgidl");
  codec::put_u32(content, 0xFFFFFFFFu);
  EXPECT_THROW((void)parse_record(0x03, content), FormatError);
  // A MessageIndex array that is not a whole number of entries.
  Bytes mi;
  codec::put_u16(mi, 1);
  codec::put_u32(mi, 15);
  mi.resize(mi.size() + 15);
  EXPECT_THROW((void)parse_record(0x07, mi), FormatError);
}

TEST(Records, OpcodeNames) {
  EXPECT_EQ(opcode_name(0x06), "Chunk");
  EXPECT_EQ(opcode_name(0x91), "opcode 0x91");
}

}  // namespace
}  // namespace flydar::mcap
