#include "mcap_scans.hpp"

#include <stdexcept>

#include "ScanPubSubTypes.h"
#include "flydar/dds/topics.hpp"
#include "flydar/mcap/reader.hpp"
#include "flydar/record/cdr.hpp"

namespace flydar::slam {

McapScanCounters read_mcap_scans(const std::string& path, const std::function<void(const msg::PlanarScan&)>& on_scan,
                                 const std::function<void(double)>& progress) {
  const std::string topic(topics::kScan);
  mcap::Reader reader(path);  // throws on a missing file or one that is not MCAP
  const mcap::Channel* channel = reader.channel_by_topic(topic);
  if (!channel) throw std::runtime_error(path + ": no " + topic + " channel in the recording");
  const auto schema = reader.schemas().find(channel->schema_id);
  const std::string type = schema == reader.schemas().end() ? "" : schema->second.name;
  if (channel->message_encoding != "cdr" || type != "flydar::msg::PlanarScan") {
    throw std::runtime_error(path + ": channel " + topic + " holds '" + channel->message_encoding + "' / '" + type +
                             "', expected cdr / flydar::msg::PlanarScan");
  }
  const auto counts = reader.statistics().channel_message_counts;
  const auto total_it = counts.find(channel->id);
  const std::uint64_t total = total_it == counts.end() ? 0 : total_it->second;

  McapScanCounters c;
  mcap::MessageView m;
  auto cursor = reader.messages({.topics = {topic}});
  while (cursor.next(m)) {
    ++c.messages;
    auto scan = record::from_cdr<msg::PlanarScanPubSubType, msg::PlanarScan>(
        std::span<const std::uint8_t>(m.message.data.data(), m.message.data.size()));
    if (!scan) {
      ++c.undecodable;
      continue;
    }
    on_scan(*scan);
    if (progress && total > 0 && c.messages % 20 == 0)
      progress(static_cast<double>(c.messages) / static_cast<double>(total));
  }
  c.problems = reader.problems().size();
  if (progress) progress(1.0);
  return c;
}

}  // namespace flydar::slam
