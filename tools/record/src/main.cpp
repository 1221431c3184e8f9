// flydar-record: records flydar/* topics from DDS into an MCAP file (see README.md).
//
//   flydar-record -o FILE.mcap [TOPIC ...] [--duration-s S] [--compression zstd|none] ...
//   flydar-record --recover UNFINISHED.mcap -o FILE.mcap
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <iostream>
#include <set>

#include "config.hpp"
#include "flydar/common/cli.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/mcap/reader.hpp"
#include "flydar/mcap/recover.hpp"
#include "flydar/record/endpoints.hpp"
#include "flydar/record/recording.hpp"

namespace flydar {
namespace {
using namespace std::chrono_literals;

struct Options {
  cli::CommonOptions common;
  record::RecordingConfig rec;
  std::string compression = "zstd";
  std::vector<std::string> topics;
  double duration_s = 0.0;
  std::string recover_input;
  bool no_fsync = false;
};

std::string host_name() {
  char buf[256] = {0};
  return gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : "unknown";
}

std::string joined(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

int run_recover(const Options& o) {
  if (!std::filesystem::exists(o.recover_input)) throw cli::UsageError("--recover: no such file " + o.recover_input);
  mcap::WriterOptions w;
  w.compression = o.rec.compression;
  w.chunk_size_bytes = o.rec.chunk_size_kib * 1024;
  w.library = "flydar-record --recover (flydar_mcap)";
  mcap::RecoverResult r;
  try {
    r = mcap::recover(o.recover_input, o.rec.output_path, w);
  } catch (const mcap::FormatError& e) {
    throw cli::UsageError(o.recover_input + ": " + e.what());
  }
  for (const auto& p : r.problems) spdlog::warn("{}", p);
  spdlog::info("recovered {} messages from {} ({}) into {}", r.messages, o.recover_input,
               r.input_complete ? "it was complete" : "unfinished file", o.rec.output_path);
  return cli::kExitOk;
}

int run_record(const Options& o, const std::string& command_line) {
  std::vector<std::string> topics = o.topics;
  if (topics.empty()) {
    for (const auto& t : record::known_topics()) topics.emplace_back(t.topic);
  }
  std::set<std::string> seen;
  for (const auto& t : topics) {
    if (!record::find_topic(t)) throw cli::UsageError("unknown topic '" + t + "' (flydar-record --help lists them)");
    if (!seen.insert(t).second) throw cli::UsageError("topic '" + t + "' given twice");
  }

  dds::Node node("record", o.common);
  std::string topic_list;
  for (const auto& t : topics) topic_list += (topic_list.empty() ? "" : ",") + t;
  record::Recording rec(o.rec, {{"host", host_name()},
                                {"command_line", command_line},
                                {"start_utc", format_utc(host_now_ns())},
                                {"pid", std::to_string(::getpid())},
                                {"topics", topic_list},
                                {"dds_domain", std::to_string(node.participant().domain())}});
  for (const auto& t : topics) rec.add_topic(t, std::string(record::find_topic(t)->type_name));

  HealthCounters& health = node.health();
  std::vector<std::unique_ptr<record::RecordingReader>> readers;
  auto sink = [&rec, &health](std::string_view topic, std::vector<std::uint8_t> cdr, std::int64_t source_ns) {
    const std::string t(topic);
    if (rec.push(t, std::move(cdr), host_now_ns(), source_ns)) {
      health.in();
    } else {
      health.drop(t + ":queue_full");
    }
  };
  for (const auto& t : topics) readers.push_back(record::make_recording_reader(node.participant(), t, sink));
  spdlog::info("recording {} topics to {}", topics.size(), o.rec.output_path);

  const std::int64_t start = monotonic_now_ns();
  std::map<std::string, std::uint64_t> lost_seen;
  auto poll = [&] {
    health.out(rec.drain(host_now_ns()));
    for (const auto& r : readers) {
      const std::uint64_t lost = r->lost() + r->rejected();
      std::uint64_t& seen_lost = lost_seen[r->topic()];
      if (lost > seen_lost) {
        health.drop(r->topic() + ":lost", lost - seen_lost);
        seen_lost = lost;
        rec.note_lost(r->topic(), lost);
      }
    }
  };
  while (!shutdown::wait_for(50ms)) {
    poll();
    if (o.duration_s > 0 && ns_to_s(monotonic_now_ns() - start) >= o.duration_s) break;
  }
  readers.clear();  // no more callbacks
  poll();
  rec.finish({{"stop_utc", format_utc(host_now_ns())},
              {"stopped_by", shutdown::signal_number() ? "signal " + std::to_string(shutdown::signal_number())
                                                       : (shutdown::requested() ? "request" : "duration")}});
  std::uint64_t total = 0, dropped = 0, lost = 0;
  for (const auto& [topic, c] : rec.counters()) {
    total += c.written;
    dropped += c.dropped;
    lost += c.lost;
    if (c.received || c.lost) {
      spdlog::info("  {:<20} {:>9} written {:>6} dropped {:>6} lost", topic, c.written, c.dropped, c.lost);
    }
  }
  spdlog::info("{}: {} messages, {} dropped, {} lost", o.rec.output_path, total, dropped, lost);
  return cli::kExitOk;
}

int main_impl(int argc, char** argv) {
  Options o;
  if (auto cfg = cli::find_config_path(argc, argv)) {
    record::load_recording_config(*cfg, o.rec);
    o.compression = o.rec.compression == mcap::Compression::Zstd ? "zstd" : "none";
  }
  std::string topics_help = "Topics to record (default: all):";
  for (const auto& t : record::known_topics()) topics_help += " " + std::string(t.topic);
  CLI::App app{"Record Flydar DDS topics into an MCAP file (omgidl schemas, CDR messages)", "flydar-record"};
  cli::add_common(app, o.common);
  app.add_option("-o,--output", o.rec.output_path, "Output MCAP file")->required();
  app.add_option("topics", o.topics, topics_help);
  app.add_option("--duration-s", o.duration_s, "Stop after S seconds (default: at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--compression", o.compression, "Chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}))
      ->capture_default_str();
  app.add_option("--zstd-level", o.rec.zstd_level, "zstd level")->check(CLI::Range(1, 19))->capture_default_str();
  app.add_option("--chunk-size-kib", o.rec.chunk_size_kib, "Chunk size, KiB (uncompressed)")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app.add_option("--flush-interval-s", o.rec.flush_interval_s, "Write the open chunk at least this often, s")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--queue-limit-mib", o.rec.queue_limit_mib,
                 "Bytes waiting for the disk before samples are dropped, MiB")
      ->check(CLI::Range(1, 1 << 16))
      ->capture_default_str();
  app.add_flag("--no-fsync", o.no_fsync, "Do not fsync each chunk (faster; a power loss may lose more)");
  app.add_option("--recover", o.recover_input,
                 "Rewrite an unfinished recording (after a crash) into -o as a complete file; no DDS");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  o.rec.compression = o.compression == "zstd" ? mcap::Compression::Zstd : mcap::Compression::None;
  if (o.no_fsync) o.rec.fsync = false;
  if (!o.recover_input.empty()) {
    if (!o.topics.empty()) throw cli::UsageError("--recover takes no topics");
    log::init("record", o.common.log_level);
    return run_recover(o);
  }
  return run_record(o, joined(argc, argv));
}

}  // namespace
}  // namespace flydar

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-record", [&] { return flydar::main_impl(argc, argv); });
}
