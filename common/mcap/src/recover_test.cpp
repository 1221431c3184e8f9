#include "flydar/mcap/recover.hpp"

#include <gtest/gtest.h>

#include "flydar/mcap/reader.hpp"
#include "test_util.hpp"

namespace flydar::mcap {
namespace {

TEST(Recover, AnUnfinishedFileBecomesACompleteOne) {
  const std::string path = test::temp_path("full.mcap");
  const auto written = test::write_sample_file(path, 80);
  const Bytes full = test::read_file(path);
  Reader whole(path);
  const auto& chunks = whole.chunk_indexes();
  ASSERT_GT(chunks.size(), 4u);
  // Cut in the middle of chunk 3: chunks 0..2 are complete.
  const auto& c3 = chunks[3];
  const std::string cut = test::temp_path("cut.mcap");
  test::write_file(cut, ByteSpan(full).first(c3.chunk_start_offset + c3.chunk_length / 2));
  {
    Writer w(test::temp_path("unused.mcap"));  // the library is usable while another file is open
  }
  const std::string out = test::temp_path("recovered.mcap");
  const RecoverResult res = recover(cut, out);
  EXPECT_FALSE(res.input_complete);
  EXPECT_FALSE(res.problems.empty());
  std::size_t expected = 0;
  for (const auto& w : written) expected += w.message.log_time <= chunks[2].message_end_time ? 1 : 0;
  EXPECT_EQ(res.messages, expected);

  Reader r(out);
  EXPECT_TRUE(r.indexed());
  EXPECT_TRUE(r.complete());
  EXPECT_TRUE(r.problems().empty());
  EXPECT_TRUE(r.verify().empty());
  const auto got = test::read_all(r);
  ASSERT_EQ(got.size(), expected);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].message.data, written[i].message.data);
    EXPECT_EQ(got[i].message.log_time, written[i].message.log_time);
    EXPECT_EQ(got[i].channel->topic, written[i].topic);
  }
  EXPECT_EQ(r.channel_by_topic("flydar/b")->metadata.at("k"), "v");
  const auto md = r.metadata();
  ASSERT_EQ(md.size(), 1u);
  EXPECT_EQ(md[0].name, "flydar.recovery");
  EXPECT_EQ(md[0].metadata.at("source_complete"), "false");
}

TEST(Recover, ACompleteFileIsCopiedWhole) {
  const std::string path = test::temp_path("full.mcap");
  const auto written = test::write_sample_file(path, 50);
  const std::string out = test::temp_path("copy.mcap");
  WriterOptions o;
  o.compression = Compression::None;
  const RecoverResult res = recover(path, out, o);
  EXPECT_TRUE(res.input_complete);
  EXPECT_TRUE(res.problems.empty()) << res.problems.front();
  EXPECT_EQ(res.messages, written.size());
  Reader r(out);
  EXPECT_EQ(test::read_all(r).size(), written.size());
}

}  // namespace
}  // namespace flydar::mcap
