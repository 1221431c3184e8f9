// flydar-contract: a live demonstration and check of the message contract over Fast DDS.
//
//   flydar-contract publish   [--count N] [--period-ms P] [--wait-s S] [--digests FILE]
//   flydar-contract subscribe [--count N] [--timeout-s S]
//   flydar-contract demo      [--count N]     (spawns a subscriber process, then publishes)
//
// The publisher sends N deterministic samples of every contract type on its real topic; the
// subscriber regenerates each expected sample from its index and compares every field (the
// generated operator== and a canonical digest), printing what arrived. Exit 0 when every type
// arrived complete and equal.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <functional>
#include <future>
#include <sstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/contract/samples.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"

extern char** environ;

namespace flydar {
namespace {
using namespace std::chrono_literals;

struct Options {
  cli::CommonOptions common;
  std::uint32_t count = 5;
  int period_ms = 20;
  double wait_s = 20.0;
  double timeout_s = 30.0;
  std::string digests;
};

dds::ParticipantOptions participant_options(const Options& o, const std::string& name) {
  dds::ParticipantOptions p;
  p.name = name;
  p.profile_file = o.common.dds_profile;
  return p;
}

// ---- publishing ----
template <typename T>
struct Pub {
  std::string topic;
  std::unique_ptr<dds::Writer<T>> writer;
};

template <typename T>
bool publish_type(dds::Participant& p, std::string_view topic, const Options& o, std::ostream* digests) {
  dds::Writer<T> w(p, topic);
  if (!w.wait_for_matched(1, std::chrono::milliseconds(static_cast<int>(o.wait_s * 1000)))) {
    spdlog::error("{}: no subscriber matched within {} s", topic, o.wait_s);
    return false;
  }
  std::this_thread::sleep_for(100ms);  // let every matched reader finish discovery of us
  for (std::uint32_t k = 0; k < o.count; ++k) {
    const T s = contract::make<T>(k);
    if (!w.write(s)) {
      spdlog::error("{}: write {} failed", topic, k);
      return false;
    }
    if (digests) *digests << topic << " " << k << " " << contract::digest(s) << "\n";
    std::this_thread::sleep_for(std::chrono::milliseconds(o.period_ms));
  }
  if (!w.wait_for_acknowledgments(5s)) spdlog::warn("{}: not every sample acknowledged", topic);
  spdlog::info("published {} x {}", o.count, topic);
  return true;
}

int run_publish(const Options& o) {
  dds::Participant p(participant_options(o, "contract-publisher"));
  std::unique_ptr<std::ofstream> file;
  if (!o.digests.empty()) {
    file = std::make_unique<std::ofstream>(o.digests);
    if (!*file) throw cli::UsageError("--digests: cannot write " + o.digests);
  }
  std::ostream* d = file.get();
  // All writers exist at once so the subscriber matches everything quickly.
  bool ok = true;
  std::vector<std::function<bool()>> jobs;
  // Digest lines are collected per type, then written in type order.
  std::vector<std::ostringstream> lines(10);
  auto collect = [&](auto tag, std::string_view topic) {
    using T = decltype(tag);
    auto* out = &lines[jobs.size()];
    jobs.emplace_back([&p, &o, topic, out, d] { return publish_type<T>(p, topic, o, d ? out : nullptr); });
  };
  collect(msg::ImuSample{}, topics::kImu);
  collect(msg::RateEstimate{}, topics::kRate);
  collect(msg::RangeBatch{}, topics::kLaser);
  collect(msg::PlanarScan{}, topics::kScan);
  collect(msg::Pose2DStamped{}, topics::kPose);
  collect(msg::OccupancyGrid{}, topics::kMap);
  collect(msg::Health{}, topics::kHealth);
  collect(msg::TruthRate{}, topics::kTruthRate);
  collect(msg::TruthPose{}, topics::kTruthPose);
  collect(msg::TruthLaser{}, topics::kTruthLaser);
  std::vector<std::future<bool>> running;
  for (auto& job : jobs) running.push_back(std::async(std::launch::async, job));
  for (auto& r : running) ok = r.get() && ok;
  if (d) {
    for (auto& l : lines) *d << l.str();
  }
  return ok ? cli::kExitOk : cli::kExitRuntime;
}

// ---- subscribing ----
struct TypeTally {
  std::set<std::uint32_t> good;
  std::uint64_t mismatched = 0;
  bool latest_only = false;  // Latest family: only the newest sample is guaranteed
};

class Tally {
 public:
  void add(const std::string& topic, std::uint32_t k, bool equal, const std::string& digest) {
    std::lock_guard lock(m_);
    auto& t = types_[topic];
    if (equal) {
      t.good.insert(k);
    } else {
      ++t.mismatched;
    }
    std::cout << (equal ? "ok       " : "MISMATCH ") << topic << " #" << k << "  " << digest.substr(0, 110)
              << (digest.size() > 110 ? " ..." : "") << "\n";
  }
  void latest_only(const std::string& topic) {
    std::lock_guard lock(m_);
    types_[topic].latest_only = true;
  }
  bool complete(std::uint32_t count, std::size_t n_types) {
    std::lock_guard lock(m_);
    if (types_.size() < n_types) return false;
    for (auto& [topic, t] : types_) {
      if (t.mismatched) return false;
      if (t.latest_only ? !t.good.count(count - 1) : t.good.size() < count) return false;
    }
    return true;
  }
  void report(std::uint32_t count) {
    std::lock_guard lock(m_);
    std::cout << "\nsummary (" << count << " samples per type expected)\n";
    for (auto& [topic, t] : types_) {
      std::cout << "  " << topic << ": " << t.good.size() << " equal, " << t.mismatched << " mismatched"
                << (t.latest_only ? " (latest-value topic)" : "") << "\n";
    }
  }

 private:
  std::mutex m_;
  std::map<std::string, TypeTally> types_;
};

template <typename T>
std::unique_ptr<dds::Reader<T>> subscribe(dds::Participant& p, std::string_view topic, Tally& tally) {
  const std::string name(topic);
  return std::make_unique<dds::Reader<T>>(p, topic, [&tally, name](const T& s, const auto&) {
    const std::uint32_t k = contract::index_of(s);
    const T expected = contract::make<T>(k);
    const bool equal = (s == expected) && contract::digest(s) == contract::digest(expected);
    tally.add(name, k, equal, contract::digest(s));
  });
}

int run_subscribe(const Options& o) {
  dds::Participant p(participant_options(o, "contract-subscriber"));
  Tally tally;
  tally.latest_only(std::string(topics::kMap));
  auto r1 = subscribe<msg::ImuSample>(p, topics::kImu, tally);
  auto r2 = subscribe<msg::RateEstimate>(p, topics::kRate, tally);
  auto r3 = subscribe<msg::RangeBatch>(p, topics::kLaser, tally);
  auto r4 = subscribe<msg::PlanarScan>(p, topics::kScan, tally);
  auto r5 = subscribe<msg::Pose2DStamped>(p, topics::kPose, tally);
  auto r6 = subscribe<msg::OccupancyGrid>(p, topics::kMap, tally);
  auto r7 = subscribe<msg::Health>(p, topics::kHealth, tally);
  auto r8 = subscribe<msg::TruthRate>(p, topics::kTruthRate, tally);
  auto r9 = subscribe<msg::TruthPose>(p, topics::kTruthPose, tally);
  auto r10 = subscribe<msg::TruthLaser>(p, topics::kTruthLaser, tally);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000));
  bool done = false;
  while (!shutdown::requested() && std::chrono::steady_clock::now() < deadline) {
    if ((done = tally.complete(o.count, 10))) break;
    shutdown::wait_for(20ms);
  }
  tally.report(o.count);
  std::cout << (done ? "every type arrived complete and equal\n" : "INCOMPLETE: see summary\n");
  return done ? cli::kExitOk : cli::kExitRuntime;
}

int run_demo(const Options& o, const char* self) {
  // Subscriber in a separate process, publisher in this one: two processes over DDS.
  std::vector<std::string> args{self, "subscribe", "--count", std::to_string(o.count), "--timeout-s", "30"};
  if (!o.common.dds_profile.empty()) {
    args.push_back("--dds-profile");
    args.push_back(o.common.dds_profile);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, self, nullptr, nullptr, argv.data(), environ) != 0) throw std::runtime_error("cannot spawn subscriber");
  spdlog::info("subscriber process {} started; publishing {} samples of each of 10 types", pid, o.count);
  const int pub_rc = run_publish(o);
  int status = 0;
  waitpid(pid, &status, 0);
  const int sub_rc = WIFEXITED(status) ? WEXITSTATUS(status) : cli::kExitRuntime;
  return pub_rc == 0 && sub_rc == 0 ? cli::kExitOk : cli::kExitRuntime;
}

// YAML keys: count, period_ms, wait_s, timeout_s (flags override them).
void load_config(const std::string& path, Options& o) {
  ConfigMap map = ConfigMap::load_file(path);
  map.get("count", o.count, 1u, 60u).get("period_ms", o.period_ms, 0, 10000);
  map.get("wait_s", o.wait_s, 0.0, 3600.0).get("timeout_s", o.timeout_s, 0.0, 3600.0);
  map.finish();
}

int main_impl(int argc, char** argv) {
  Options o;
  if (auto path = cli::find_config_path(argc, argv)) load_config(*path, o);
  CLI::App app{"Publish / receive / check every Flydar contract type over Fast DDS", "flydar-contract"};
  cli::add_common(app, o.common);
  app.require_subcommand(1);
  auto* pub = app.add_subcommand("publish", "Publish N samples of every type (waits for subscribers)");
  auto* sub = app.add_subcommand("subscribe", "Receive and check every type; exit 0 when complete");
  auto* demo = app.add_subcommand("demo", "Spawn a subscriber process and publish to it");
  for (auto* c : {pub, sub, demo}) c->add_option("--count", o.count, "Samples per type")->check(CLI::Range(1u, 60u));
  pub->add_option("--period-ms", o.period_ms, "Pause between samples, ms");
  pub->add_option("--wait-s", o.wait_s, "How long to wait for a subscriber per topic, s");
  pub->add_option("--digests", o.digests, "Write the digest of every published sample to FILE");
  sub->add_option("--timeout-s", o.timeout_s, "Give up after S seconds");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  log::init("contract", o.common.log_level);
  shutdown::install();
  if (*pub) return run_publish(o);
  if (*sub) return run_subscribe(o);
  return run_demo(o, argv[0]);
}

}  // namespace
}  // namespace flydar

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-contract", [&] { return flydar::main_impl(argc, argv); });
}
