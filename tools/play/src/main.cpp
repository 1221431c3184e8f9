// flydar-play: publishes the messages of an MCAP recording on their DDS topics (see
// tools/record/README.md): original timing scaled by --rate, or --fast (as fast as every matched
// reliable reader acknowledges), a --start/--end window, a topic filter, --loop.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <limits>
#include <map>

#include "flydar/common/cli.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/mcap/reader.hpp"
#include "flydar/play/config.hpp"
#include "flydar/play/schedule.hpp"
#include "flydar/record/endpoints.hpp"

namespace flydar {
namespace {
using namespace std::chrono_literals;

struct Options : play::PlayConfig {
  cli::CommonOptions common;
  std::string file;
  bool quiet = false;
};

struct Output {
  std::unique_ptr<record::PlaybackWriter> writer;
  play::AckPacer pacer{1};
  std::uint64_t published = 0, invalid = 0, failed = 0;
};

// The recording's topics that flydar-play can publish, checked against the recorded schema.
std::map<std::uint16_t, std::string> playable_channels(const mcap::Reader& reader, const Options& o) {
  std::map<std::uint16_t, std::string> out;
  for (const auto& t : o.topics) {
    if (!reader.channel_by_topic(t)) throw cli::UsageError("topic '" + t + "' is not in " + o.file);
  }
  for (const auto& [id, ch] : reader.channels()) {
    if (!o.topics.empty() && std::find(o.topics.begin(), o.topics.end(), ch.topic) == o.topics.end()) continue;
    const record::TopicType* known = record::find_topic(ch.topic);
    const auto schema = reader.schemas().find(ch.schema_id);
    const std::string type = schema == reader.schemas().end() ? "" : schema->second.name;
    if (!known || ch.message_encoding != "cdr" || type != known->type_name) {
      spdlog::warn("skipping channel '{}' ({} / {}): not a Flydar topic with its contract type", ch.topic,
                   ch.message_encoding, type);
      continue;
    }
    out[id] = ch.topic;
  }
  if (out.empty()) throw cli::UsageError(o.file + " holds no Flydar topic to play");
  return out;
}

int run(const Options& o) {
  if (!std::filesystem::exists(o.file)) throw cli::UsageError("no such file: " + o.file);
  std::unique_ptr<mcap::Reader> reader;
  try {
    reader = std::make_unique<mcap::Reader>(o.file);
  } catch (const mcap::FormatError& e) {
    throw cli::UsageError(o.file + ": " + e.what());
  }
  for (const auto& p : reader->problems()) spdlog::warn("{}: {}", o.file, p);
  if (!reader->complete()) spdlog::warn("{} is unfinished (no footer): playing its complete chunks", o.file);
  const auto channels = playable_channels(*reader, o);
  const auto& stats = reader->statistics();
  play::PlayWindow window;
  try {
    window = play::play_window(stats.message_start_time, stats.message_end_time, o.start_s, o.end_s);
    (void)play::Schedule(0, 0, o.rate);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }

  dds::Node node("play", o.common);
  std::map<std::string, Output> outputs;
  std::vector<std::string> topics;
  for (const auto& [id, topic] : channels) {
    if (outputs.count(topic)) continue;
    Output& out = outputs[topic];
    out.writer = record::make_playback_writer(node.participant(), topic);
    out.pacer = play::AckPacer(out.writer->history_depth());
    topics.push_back(topic);
  }
  const std::size_t want_readers = static_cast<std::size_t>(o.wait_readers >= 0 ? o.wait_readers : (o.fast ? 1 : 0));
  if (want_readers > 0) {
    const auto deadline = monotonic_now_ns() + s_to_ns(o.wait_s);
    for (auto& [topic, out] : outputs) {
      while (out.writer->matched() < want_readers && monotonic_now_ns() < deadline && !shutdown::requested()) {
        shutdown::wait_for(10ms);
      }
      if (out.writer->matched() < want_readers) {
        spdlog::warn("{}: {} of {} readers matched after {} s", topic, out.writer->matched(), want_readers, o.wait_s);
      }
    }
    shutdown::wait_for(200ms);  // let the matched readers finish discovering this writer
    spdlog::debug("readers matched");
  }

  std::uint64_t ack_timeouts = 0;
  auto wait_acks = [&](Output& out) {
    // Stopped by a signal: a reader may be gone without the middleware knowing yet; wait briefly.
    const double limit_s = shutdown::requested() ? std::min(1.0, o.ack_timeout_s) : o.ack_timeout_s;
    const auto timeout = std::chrono::milliseconds(static_cast<long>(limit_s * 1000));
    if (out.writer->matched() > 0 && !out.writer->wait_for_acknowledgments(timeout)) {
      ++ack_timeouts;
      node.health().drop(out.writer->topic() + ":ack_timeout");
    }
  };
  mcap::MessageFilter filter;
  filter.topics = topics;
  filter.start_time = window.start_log_ns;
  filter.end_time = window.end_log_ns;
  spdlog::info("playing {} topics of {} ({} messages in the file) {}", topics.size(), o.file, stats.message_count,
               o.fast ? "as fast as the readers take them" : "at rate " + std::to_string(o.rate));

  std::uint64_t in_file = 0;  // messages of the chosen channels (the whole file, not the window)
  for (const auto& [id, topic] : channels) {
    const auto n = stats.channel_message_counts.find(id);
    in_file += n == stats.channel_message_counts.end() ? 0 : n->second;
  }
  std::uint64_t total = 0;
  Progress progress("play", o.loop ? 0 : in_file, o.quiet);
  do {
    auto cursor = reader->messages(filter);
    const play::Schedule schedule(window.start_log_ns, monotonic_now_ns(), o.rate);
    mcap::MessageView m;
    while (!shutdown::requested() && cursor.next(m)) {
      if (!o.fast) {
        const std::int64_t wait = schedule.due_ns(m.message.log_time) - monotonic_now_ns();
        if (wait > 0 && shutdown::wait_for(std::chrono::nanoseconds(wait))) break;
      }
      node.health().in();
      Output& out = outputs.at(m.channel->topic);
      if (!out.writer->write_cdr(m.message.data)) {
        ++out.invalid;
        node.health().reject(out.writer->topic() + ":invalid_cdr");
        continue;
      }
      ++out.published;
      node.health().out();
      if (out.pacer.wrote()) wait_acks(out);
      progress.update(++total);
    }
  } while (o.loop && !shutdown::requested());
  spdlog::debug("all messages written; waiting for acknowledgments");
  for (auto& [topic, out] : outputs) wait_acks(out);
  spdlog::debug("acknowledged");
  progress.finish();
  for (const auto& p : reader->problems()) spdlog::warn("{}: {}", o.file, p);

  std::uint64_t invalid = 0;
  for (const auto& [topic, out] : outputs) {
    spdlog::info("  {:<20} {:>9} published {:>6} invalid, {} readers", topic, out.published, out.invalid,
                 out.writer->matched());
    invalid += out.invalid;
  }
  spdlog::info("published {} messages; {} invalid, {} acknowledgment timeouts", total, invalid, ack_timeouts);
  return invalid == 0 && ack_timeouts == 0 ? cli::kExitOk : cli::kExitRuntime;
}

int main_impl(int argc, char** argv) {
  Options o;
  if (auto cfg = cli::find_config_path(argc, argv)) play::load_play_config(*cfg, o);
  CLI::App app{"Play an MCAP recording back onto the Flydar DDS topics", "flydar-play"};
  cli::add_common(app, o.common);
  app.add_option("file", o.file, "MCAP file (complete, or unfinished after a crash)")->required();
  app.add_option("--rate", o.rate, "Speed factor on the original timing (2 = twice as fast)")->capture_default_str();
  app.add_option("--start", o.start_s, "Start this many seconds after the first message")->capture_default_str();
  app.add_option("--end", o.end_s, "Stop this many seconds after the first message (-1: the end)")
      ->capture_default_str();
  app.add_option("--topics", o.topics, "Play only these topics (default: every Flydar topic in the file)");
  app.add_flag("--loop", o.loop, "Start over at the end, until SIGINT/SIGTERM");
  app.add_flag("--fast", o.fast, "Ignore the timing: as fast as reliable readers acknowledge");
  app.add_option("--wait-readers", o.wait_readers,
                 "Readers to wait for on each topic before playing (-1: 1 with --fast, else 0)")
      ->capture_default_str();
  app.add_option("--wait-s", o.wait_s, "How long to wait for them, s")->capture_default_str();
  app.add_option("--ack-timeout-s", o.ack_timeout_s, "Longest wait for acknowledgments, s")->capture_default_str();
  app.add_flag("--quiet", o.quiet, "No progress output");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  log::init("play", o.common.log_level);
  return run(o);
}

}  // namespace
}  // namespace flydar

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-play", [&] { return flydar::main_impl(argc, argv); });
}
