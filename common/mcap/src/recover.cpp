#include "flydar/mcap/recover.hpp"

#include "flydar/mcap/reader.hpp"

namespace flydar::mcap {

RecoverResult recover(const std::string& input_path, const std::string& output_path, const WriterOptions& options) {
  ReaderOptions ro;
  ro.force_scan = true;
  Reader in(input_path, ro);
  RecoverResult result;
  result.input_complete = in.complete();
  result.chunks_in = in.statistics().chunk_count;

  Writer out(output_path, options);
  std::map<std::uint16_t, std::uint16_t> schema_ids, channel_ids;
  for (const auto& [id, s] : in.schemas()) schema_ids[id] = out.add_schema(s.name, s.encoding, s.data);
  for (const auto& [id, c] : in.channels()) {
    const auto sid = schema_ids.find(c.schema_id);
    channel_ids[id] =
        out.add_channel(sid == schema_ids.end() ? 0 : sid->second, c.topic, c.message_encoding, c.metadata);
  }
  for (const auto& m : in.metadata()) out.add_metadata(m);
  for (const auto& a : in.attachments()) out.add_attachment(a);
  auto cursor = in.messages();
  MessageView v;
  while (cursor.next(v)) {
    Message m = std::move(v.message);
    m.channel_id = channel_ids.at(m.channel_id);
    out.write(m);
    ++result.messages;
  }
  result.problems = in.problems();
  out.add_metadata(Metadata{"flydar.recovery",
                            {{"source", input_path},
                             {"source_complete", result.input_complete ? "true" : "false"},
                             {"messages", std::to_string(result.messages)},
                             {"problems", std::to_string(result.problems.size())}}});
  out.close();
  return result;
}

}  // namespace flydar::mcap
