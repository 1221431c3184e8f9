// System tests: the onboard and ground workloads in two network namespaces joined by a veth pair
// (see two_hosts.hpp), over Fast DDS with the profiles of deploy/dds/.
//
// The workload is flydar-contract (tools/contract), which publishes every contract type, pose and
// map included, and checks each received sample field by field; it runs under flydar-launch with
// the stand-in sets tests/system/sets/contract-{onboard,ground}.yaml. Needs root (namespaces,
// nftables); otherwise every test is skipped with that reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "flydar/testing/process.hpp"
#include "two_hosts.hpp"

namespace flydar::testing {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kSource = FLYDAR_SOURCE_DIR;
const std::string kOnboardSet = kSource + "/tests/system/sets/contract-onboard.yaml";
const std::string kGroundSet = kSource + "/tests/system/sets/contract-ground.yaml";
const std::string kLan = kSource + "/deploy/dds/lan.xml";

// Occurrences of `needle` in `text`.
std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}
// Samples a flydar-contract subscriber accepted (each printed as "ok       flydar/...").
std::size_t accepted(const ChildProcess& p) { return count(p.stdout_text(), "ok       flydar/"); }

class TwoHostSystem : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!can_make_namespaces()) {
      std::cout << "SKIPPED: needs root for network namespaces\n";
      GTEST_SKIP() << "SKIPPED: needs root for network namespaces";
    }
    dir_ = temp_dir("system");
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_, ec);
    if (HasFailure()) std::cout << "test files kept in " << dir_ << "\n";
  }
  std::map<std::string, std::string> env(std::map<std::string, std::string> extra = {}) const {
    extra.emplace("FLYDAR_LOG_LEVEL", "warn");
    extra.emplace("FLYDAR_DDS_DOMAIN", std::to_string(unique_domain()));
    return extra;
  }
  // flydar-launch SET in namespace `ns`, logs in dir_/<tag>.
  std::unique_ptr<ChildProcess> launch(const TwoHosts& hosts, const std::string& ns, const std::string& set,
                                       const std::string& tag, std::map<std::string, std::string> extra = {}) {
    return hosts.spawn(ns, bin_path("flydar-launch"), {set, "--log-dir", dir_ + "/" + tag}, env(std::move(extra)));
  }
  std::unique_ptr<ChildProcess> contract(const TwoHosts& hosts, const std::string& ns, const std::string& profile,
                                         std::vector<std::string> args) {
    args.insert(args.begin(), {"--dds-profile", profile});
    return hosts.spawn(ns, bin_path("flydar-contract"), args, env());
  }
  // Expects the ground set to have received every type, pose and map among them.
  static void expect_complete(ChildProcess& ground, ChildProcess& onboard, int count) {
    const auto g = ground.wait(120s);
    const auto o = onboard.wait(60s);
    const std::string out = ground.stdout_text();
    ASSERT_TRUE(g.has_value()) << out;
    ASSERT_TRUE(o.has_value()) << onboard.stdout_text();
    EXPECT_EQ(*g, 0) << out << ground.stderr_text();
    EXPECT_EQ(*o, 0) << onboard.stdout_text() << onboard.stderr_text();
    EXPECT_NE(out.find("[contract-subscriber] every type arrived complete and equal"), std::string::npos) << out;
    EXPECT_NE(out.find("flydar/pose: " + std::to_string(count) + " equal, 0 mismatched"), std::string::npos) << out;
    EXPECT_NE(out.find("flydar/map: "), std::string::npos) << out;  // complete = its newest sample arrived
    EXPECT_EQ(out.find("MISMATCH"), std::string::npos) << out;
  }
  std::string dir_;
};

TEST_F(TwoHostSystem, GroundReceivesPoseAndMapFromTheOnboardSet) {
  TwoHosts hosts;
  auto ground = launch(hosts, hosts.ground(), kGroundSet, "ground");
  auto onboard = launch(hosts, hosts.onboard(), kOnboardSet, "onboard");
  expect_complete(*ground, *onboard, 8);
  // The launcher kept per-service logs and rendered the profile.
  std::ifstream log(dir_ + "/ground/contract-subscriber.log");
  std::stringstream ss;
  ss << log.rdbuf();
  EXPECT_NE(ss.str().find("flydar/pose: 8 equal"), std::string::npos) << ss.str();
  EXPECT_TRUE(fs::exists(dir_ + "/onboard/dds/contract-publisher.xml"));
}

TEST_F(TwoHostSystem, ReliableTopicsLoseNothingWithTwentyPercentPacketLoss) {
  TwoHosts hosts;
  // 20 % of the user-traffic packets each way across the veth. Discovery is left lossless: the
  // workload starts writing as soon as its writer has matched the reader, and samples sent before
  // the reader has (lossily) discovered the writer are outside reliable delivery by definition.
  hosts.add_loss(hosts.ground(), 20, TwoHosts::Traffic::UserData);
  // 25 Hz per topic, 40 samples: 2.5 times the nominal scan and pose rates. A lost sample must be
  // repaired before KEEP_LAST (depth 32 for scan and pose) overwrites it in the writer's history:
  // 1.28 s at this rate (at 50 Hz, 0.64 s, a loaded CI machine missed it twice in about ten runs).
  auto ground = launch(hosts, hosts.ground(), kGroundSet, "ground", {{"FLYDAR_CONTRACT_COUNT", "40"}});
  auto onboard = launch(hosts, hosts.onboard(), kOnboardSet, "onboard",
                        {{"FLYDAR_CONTRACT_COUNT", "40"}, {"FLYDAR_CONTRACT_PERIOD_MS", "40"}});
  expect_complete(*ground, *onboard, 40);
  const std::uint64_t dropped = hosts.dropped(hosts.ground(), "flydar_loss");
  std::cout << "packets dropped by the 20 % loss rules: " << dropped << "\n";
  RecordProperty("packets_dropped", static_cast<int>(dropped));
  EXPECT_GT(dropped, 20u) << "the loss rules dropped (almost) nothing: the test would prove nothing";
}

TEST_F(TwoHostSystem, DiscoveryServerFindsPeersWithoutMulticast) {
  TwoHosts hosts(/*multicast=*/false);
  // Control: simple (multicast) discovery cannot work on this link.
  {
    auto sub = contract(hosts, hosts.ground(), kLan, {"subscribe", "--count", "2", "--timeout-s", "6"});
    auto pub = contract(hosts, hosts.onboard(), kLan, {"publish", "--count", "2", "--wait-s", "6"});
    EXPECT_EQ(pub->wait(60s).value_or(-1), 1) << pub->stderr_text();
    EXPECT_EQ(sub->wait(60s).value_or(-1), 1) << sub->stdout_text();
    EXPECT_EQ(accepted(*sub), 0u) << sub->stdout_text();
  }
  // The discovery server runs in the onboard namespace; every participant is its client.
  const std::map<std::string, std::string> ds{
      {"FLYDAR_DDS_TEMPLATE", kSource + "/deploy/dds/discovery-client.xml"},
      {"FLYDAR_DISCOVERY_ADDRESS", TwoHosts::kOnboardAddress},
      {"FLYDAR_DISCOVERY_PORT", "11811"}};
  auto with_server = ds;
  with_server["FLYDAR_DISCOVERY_SERVER"] = "true";
  auto ground = launch(hosts, hosts.ground(), kGroundSet, "ground", ds);
  auto onboard = launch(hosts, hosts.onboard(), kOnboardSet, "onboard", with_server);
  expect_complete(*ground, *onboard, 8);
  EXPECT_NE(onboard->stdout_text().find("started discovery-server"), std::string::npos) << onboard->stdout_text();
}

class SecureTwoHostSystem : public TwoHostSystem {
 protected:
  void SetUp() override {
    TwoHostSystem::SetUp();
    if (IsSkipped()) return;
    const std::string make = kSource + "/deploy/security/make-security.sh";
    project_ = dir_ + "/project";
    rogue_ = dir_ + "/rogue";
    forged_ = dir_ + "/forged";
    auto r = run_command("/bin/bash", {make, project_}, 120s);
    ASSERT_EQ(r.code, 0) << r.output;
    // Another CA, whose permissions grant everything, also to a subject named like the project's
    // ground station.
    {
      std::ofstream grants(dir_ + "/rogue-grants.txt");
      grants << "ground               ground  *  *\ncontract-publisher   any     *  -\ncontract-subscriber  any     -  *\n";
    }
    r = run_command("/bin/bash", {make, rogue_, "--grants", dir_ + "/rogue-grants.txt", "--ca-name", "Rogue CA"}, 120s);
    ASSERT_EQ(r.code, 0) << r.output;
    // Forged: the project's real ground certificate and key, with permissions (and governance)
    // signed by the rogue CA that grant every topic.
    fs::create_directories(forged_ + "/ca");
    fs::create_directories(forged_ + "/identities/ground");
    fs::copy_file(project_ + "/ca/identity_ca.pem", forged_ + "/ca/identity_ca.pem");
    fs::copy_file(rogue_ + "/ca/permissions_ca.pem", forged_ + "/ca/permissions_ca.pem");
    fs::copy_file(rogue_ + "/governance.p7s", forged_ + "/governance.p7s");
    for (const char* f : {"cert.pem", "key.pem"})
      fs::copy_file(project_ + "/identities/ground/" + f, forged_ + "/identities/ground/" + f);
    fs::copy_file(rogue_ + "/identities/ground/permissions.p7s", forged_ + "/identities/ground/permissions.p7s");
  }
  // deploy/dds/secure.xml rendered for `identity` from the material in `security_dir`.
  std::string profile(const std::string& security_dir, const std::string& identity) {
    const std::string out = dir_ + "/" + fs::path(security_dir).filename().string() + "-" + identity + ".xml";
    const auto r = run_command(bin_path("flydar-launch"),
                               {"render", kSource + "/deploy/dds/secure.xml", "-o", out, "--service", identity, "--set",
                                "FLYDAR_SECURITY_DIR=" + security_dir});
    EXPECT_EQ(r.code, 0) << r.output;
    return out;
  }
  std::string project_, rogue_, forged_;
};

TEST_F(SecureTwoHostSystem, OnlyProjectParticipantsWithTheGrantReadOrWrite) {
  TwoHosts hosts;
  const std::map<std::string, std::string> secure{{"FLYDAR_DDS_TEMPLATE", kSource + "/deploy/dds/secure.xml"},
                                                  {"FLYDAR_SECURITY_DIR", project_}};
  // Intruders in the ground namespace, each a way of lacking the project's credentials.
  struct Intruder {
    std::string what, profile;
  };
  const std::vector<Intruder> readers = {
      {"no security at all", kLan},
      {"certificate from another CA", profile(rogue_, "contract-subscriber")},
      {"project certificate without a subscribe grant", profile(project_, "contract-publisher")},
      {"project certificate with permissions signed by another CA", profile(forged_, "ground")},
  };
  const std::vector<Intruder> writers = {
      {"no security at all", kLan},
      {"certificate from another CA", profile(rogue_, "contract-publisher")},
      {"project certificate without a publish grant", profile(project_, "contract-subscriber")},
      {"project certificate with permissions signed by another CA", profile(forged_, "ground")},
  };

  // 1. The secure sets exchange everything while the intruders listen: they read nothing.
  {
    std::vector<std::unique_ptr<ChildProcess>> spies;
    for (const auto& i : readers)
      spies.push_back(contract(hosts, hosts.ground(), i.profile, {"subscribe", "--count", "8", "--timeout-s", "15"}));
    std::this_thread::sleep_for(1s);
    auto ground = launch(hosts, hosts.ground(), kGroundSet, "ground", secure);
    auto onboard = launch(hosts, hosts.onboard(), kOnboardSet, "onboard", secure);
    expect_complete(*ground, *onboard, 8);
    for (std::size_t k = 0; k < readers.size(); ++k) {
      const auto rc = spies[k]->wait(60s);
      EXPECT_EQ(accepted(*spies[k]), 0u) << readers[k].what << " read samples:\n" << spies[k]->stdout_text();
      EXPECT_NE(rc.value_or(0), 0) << readers[k].what << ": the subscriber reported success";
    }
  }
  // 2. The intruders publish; a secure project subscriber accepts nothing from them.
  {
    auto victim = launch(hosts, hosts.onboard(), kGroundSet, "victim",
                         [&] {
                           auto e = secure;
                           e["FLYDAR_CONTRACT_TIMEOUT_S"] = "15";
                           return e;
                         }());
    std::vector<std::unique_ptr<ChildProcess>> forgers;
    for (const auto& i : writers)
      forgers.push_back(contract(hosts, hosts.ground(), i.profile, {"publish", "--count", "8", "--wait-s", "10"}));
    for (std::size_t k = 0; k < writers.size(); ++k) {
      const auto rc = forgers[k]->wait(60s);
      EXPECT_NE(rc.value_or(0), 0) << writers[k].what << ": the publisher found a subscriber\n"
                                   << forgers[k]->stderr_text();
    }
    const auto rc = victim->wait(60s);
    const std::string out = victim->stdout_text();
    EXPECT_EQ(rc.value_or(0), 1) << out;
    EXPECT_EQ(count(out, "ok       flydar/"), 0u) << "the secure subscriber accepted intruder samples:\n" << out;
    EXPECT_NE(out.find("INCOMPLETE"), std::string::npos) << out;
  }
}

}  // namespace
}  // namespace flydar::testing
