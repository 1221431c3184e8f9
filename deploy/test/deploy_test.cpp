// Everything deploy/ ships is loaded and checked: every service set parses (and names the services
// the issue asks for), every Fast DDS profile creates a participant with the intended transport,
// discovery and security settings, the security generator grants each identity exactly its
// topics with valid S/MIME signatures, the systemd unit verifies, and no key or certificate is
// committed.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "flydar/common/config.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/launch/service_set.hpp"
#include "flydar/launch/supervisor.hpp"
#include "flydar/testing/process.hpp"

namespace flydar {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kSource = FLYDAR_SOURCE_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

testing::ChildProcess run(const std::string& exe, const std::vector<std::string>& args) {
  return testing::ChildProcess(exe, args);
}

std::vector<std::string> names(const launch::ServiceSet& s) {
  std::vector<std::string> out;
  for (const auto& x : s.services) out.push_back(x.name);
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

TEST(DeploySets, EveryShippedSetLoads) {
  int n = 0;
  for (const char* folder : {"/deploy/sets", "/tests/system/sets"}) {
    for (const auto& e : fs::directory_iterator(kSource + folder)) {
      if (e.path().extension() != ".yaml") continue;
      const auto set = launch::load_service_set(e.path().string());
      EXPECT_FALSE(set.services.empty()) << e.path();
      EXPECT_TRUE(fs::exists(set.dds_profile_template)) << e.path() << ": " << set.dds_profile_template;
      ++n;
    }
  }
  EXPECT_GE(n, 5);
}

TEST(DeploySets, SetsHoldTheirServices) {
  const auto onboard = launch::load_service_set(kSource + "/deploy/sets/onboard.yaml");
  EXPECT_EQ(names(onboard), (std::vector<std::string>{"imu-gateway", "rate-estimator", "laser-gateway", "scan-assembler"}));
  EXPECT_EQ(onboard.disabled, (std::vector<std::string>{"slam"}));
  ::setenv("FLYDAR_ONBOARD_SLAM", "true", 1);
  EXPECT_TRUE(has(names(launch::load_service_set(kSource + "/deploy/sets/onboard.yaml")), "slam"));
  ::unsetenv("FLYDAR_ONBOARD_SLAM");

  const auto ground = launch::load_service_set(kSource + "/deploy/sets/ground.yaml");
  EXPECT_EQ(names(ground), (std::vector<std::string>{"slam", "ground", "recorder"}));
  ::setenv("FLYDAR_DISCOVERY_SERVER", "true", 1);
  ::setenv("FLYDAR_DISCOVERY_ADDRESS", "10.77.0.2", 1);
  const auto with_server = launch::load_service_set(kSource + "/deploy/sets/ground.yaml");
  ::unsetenv("FLYDAR_DISCOVERY_SERVER");
  ::unsetenv("FLYDAR_DISCOVERY_ADDRESS");
  ASSERT_EQ(names(with_server).front(), "discovery-server");  // first: everything else waits for it
  EXPECT_TRUE(has(with_server.services.front().args, "10.77.0.2"));
  EXPECT_FALSE(with_server.services.front().use_dds_profile);

  const auto all = launch::load_service_set(kSource + "/deploy/sets/sim-all.yaml");
  for (const char* s : {"sim", "imu-gateway", "rate-estimator", "laser-gateway", "scan-assembler", "slam", "ground",
                        "recorder"})
    EXPECT_TRUE(has(names(all), s)) << s;
  for (const auto& s : all.services) EXPECT_EQ(s.stop_set_on_exit, s.name == "sim") << s.name;
}

// Every configuration file a set hands to a service is accepted by that service: with --help the
// executable loads the file (unknown keys, wrong types -> exit 2) and exits 0.
TEST(DeploySets, EveryConfigFileASetPassesLoadsInItsService) {
  int checked = 0;
  for (const char* set : {"onboard.yaml", "ground.yaml", "sim-all.yaml"}) {
    for (const auto& s : launch::load_service_set(kSource + "/deploy/sets/" + set).services) {
      const auto it = std::find(s.args.begin(), s.args.end(), "--config");
      if (it == s.args.end() || it + 1 == s.args.end()) continue;
      ASSERT_TRUE(fs::exists(*(it + 1))) << set << ": " << s.name << " is given a missing " << *(it + 1);
      auto p = run(std::string(FLYDAR_BINARY_DIR) + "/bin/" + s.executable, {"--config", *(it + 1), "--help"});
      const auto rc = p.wait(20s);
      ASSERT_TRUE(rc.has_value()) << s.executable << " hung";
      EXPECT_EQ(*rc, 0) << set << ": " << s.name << " rejects " << *(it + 1) << "\n" << p.stderr_text();
      ++checked;
    }
  }
  EXPECT_GE(checked, 1) << "no set passes a configuration file any more: drop or update this test";
}

// ---- Fast DDS profiles ----
class DeployProfiles : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::temp_dir("profiles"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string render(const std::string& name, std::vector<std::pair<std::string, std::string>> vars) {
    const std::string out = dir_ + "/" + name;
    launch::render_template(kSource + "/deploy/dds/" + name, launch::chain(std::move(vars), {}), out);
    return out;
  }
  static eprosima::fastdds::dds::DomainParticipantQos qos_of(const std::string& file) {
    dds::ParticipantOptions o;
    o.name = "deploy-test";
    o.profile_file = file;
    o.domain = testing::unique_domain();
    dds::Participant p(o);
    eprosima::fastdds::dds::DomainParticipantQos q;
    p.raw()->get_qos(q);
    return q;
  }
  static std::string property(const eprosima::fastdds::dds::DomainParticipantQos& q, const std::string& name) {
    for (const auto& prop : q.properties().properties()) {
      if (prop.name() == name) return prop.value();
    }
    return "";
  }
  std::string dir_;
};

TEST_F(DeployProfiles, LanIsUdpOnlyWithSimpleDiscovery) {
  const auto q = qos_of(kSource + "/deploy/dds/lan.xml");
  EXPECT_FALSE(q.transport().use_builtin_transports);  // no shared memory: it would bypass the link
  EXPECT_EQ(q.transport().user_transports.size(), 1u);
  EXPECT_EQ(q.wire_protocol().builtin.discovery_config.discoveryProtocol,
            eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE);
  EXPECT_TRUE(property(q, "dds.sec.auth.plugin").empty());
}

TEST_F(DeployProfiles, DiscoveryClientPointsAtTheServer) {
  const std::string file = render("discovery-client.xml", {{"FLYDAR_DISCOVERY_ADDRESS", "127.0.0.1"}});
  EXPECT_NE(read(file).find("<port>11811</port>"), std::string::npos);  // the default port
  const auto q = qos_of(file);
  const auto& d = q.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(d.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(d.m_DiscoveryServers.size(), 1u);
  const auto& locators = d.m_DiscoveryServers.front().metatrafficUnicastLocatorList;
  ASSERT_FALSE(locators.empty());
  EXPECT_EQ(locators.begin()->port, 11811u);
  EXPECT_FALSE(q.transport().use_builtin_transports);
  // Without the address the template cannot be rendered, and the error names the variable.
  try {
    render("discovery-client.xml", {});
    ADD_FAILURE() << "rendered without FLYDAR_DISCOVERY_ADDRESS";
  } catch (const launch::ExpandError& e) {
    EXPECT_NE(std::string(e.what()).find("FLYDAR_DISCOVERY_ADDRESS"), std::string::npos) << e.what();
  }
}

TEST_F(DeployProfiles, SecureProfileUsesTheGeneratedMaterial) {
  const std::string sec = dir_ + "/security";
  auto make = run("/bin/bash", {kSource + "/deploy/security/make-security.sh", sec});
  ASSERT_EQ(make.wait(180s).value_or(-1), 0) << make.stderr_text();
  const std::string file = render("secure.xml", {{"FLYDAR_SECURITY_DIR", sec}, {"FLYDAR_SERVICE", "slam"}});
  const auto q = qos_of(file);  // creating the participant validates certificate, governance, permissions
  EXPECT_EQ(property(q, "dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(property(q, "dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(property(q, "dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  EXPECT_EQ(property(q, "dds.sec.auth.builtin.PKI-DH.identity_certificate"),
            "file://" + sec + "/identities/slam/cert.pem");
  // Another identity's key with this certificate is refused at participant creation.
  fs::copy_file(sec + "/identities/ground/key.pem", sec + "/identities/slam/key.pem",
                fs::copy_options::overwrite_existing);
  EXPECT_ANY_THROW(qos_of(file));
}

// ---- security material ----
TEST(DeploySecurity, EachIdentityIsGrantedExactlyItsTopicsAndEverythingIsSigned) {
  const std::string sec = testing::temp_dir("security");
  auto make = run("/bin/bash", {kSource + "/deploy/security/make-security.sh", sec});
  ASSERT_EQ(make.wait(180s).value_or(-1), 0) << make.stderr_text();

  // grants.txt, parsed independently of the script.
  std::istringstream grants(read(kSource + "/deploy/security/grants.txt"));
  std::string line;
  int identities = 0;
  auto topics = [](const std::string& list) {
    std::set<std::string> out;
    if (list == "-") return out;
    std::stringstream ss(list);
    std::string t;
    while (std::getline(ss, t, ',')) out.insert("flydar/" + t);
    return out;
  };
  auto section = [](const std::string& xml, const std::string& tag) {
    std::set<std::string> out;
    const auto a = xml.find("<" + tag + ">"), b = xml.find("</" + tag + ">");
    if (a == std::string::npos) return out;
    const std::string body = xml.substr(a, b - a);
    static const std::regex topic("<topic>([^<]+)</topic>");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), topic); it != std::sregex_iterator(); ++it)
      out.insert((*it)[1].str());
    return out;
  };
  while (std::getline(grants, line)) {
    std::istringstream f(line);
    std::string name, host, pub, sub;
    if (!(f >> name) || name[0] == '#') continue;
    f >> host >> pub >> sub;
    ++identities;
    const std::string id = sec + "/identities/" + name;
    const std::string perm = read(id + "/permissions.xml");
    EXPECT_EQ(section(perm, "publish"), topics(pub)) << name;
    EXPECT_EQ(section(perm, "subscribe"), topics(sub)) << name;
    EXPECT_NE(perm.find("<subject_name>CN=" + name + ",OU=" + host + ",O=Flydar</subject_name>"), std::string::npos)
        << perm;
    EXPECT_NE(perm.find("<default>DENY</default>"), std::string::npos);
    struct stat st{};
    ASSERT_EQ(::stat((id + "/key.pem").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0077, 0u) << name << ": private key readable by others";
    auto verify = run("/usr/bin/openssl", {"smime", "-verify", "-in", id + "/permissions.p7s", "-CAfile",
                                           sec + "/ca/permissions_ca.pem", "-out", "/dev/null"});
    EXPECT_EQ(verify.wait(60s).value_or(-1), 0) << name << ": " << verify.stderr_text();
    auto cert = run("/usr/bin/openssl", {"verify", "-CAfile", sec + "/ca/identity_ca.pem", id + "/cert.pem"});
    EXPECT_EQ(cert.wait(60s).value_or(-1), 0) << name << ": " << cert.stdout_text() << cert.stderr_text();
  }
  EXPECT_GE(identities, 8);
  // The slam service, for instance: scans in, pose / map / health out, nothing else.
  const std::string slam = read(sec + "/identities/slam/permissions.xml");
  EXPECT_EQ(section(slam, "subscribe"), (std::set<std::string>{"flydar/scan"}));
  auto gov = run("/usr/bin/openssl", {"smime", "-verify", "-in", sec + "/governance.p7s", "-CAfile",
                                      sec + "/ca/permissions_ca.pem", "-out", "/dev/null"});
  EXPECT_EQ(gov.wait(60s).value_or(-1), 0) << gov.stderr_text();
  const std::string governance = read(sec + "/governance.xml");
  EXPECT_NE(governance.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(governance.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  std::error_code ec;
  fs::remove_all(sec, ec);
}

TEST(DeploySecurity, NoKeyOrCertificateIsCommitted) {
  if (!fs::exists(kSource + "/.git")) {
    std::cout << "SKIPPED: the source folder is not a git checkout\n";
    GTEST_SKIP() << "the source folder is not a git checkout";
  }
  auto git = run("/usr/bin/git", {"-C", kSource, "ls-files", "*.pem", "*.key", "*.p7s", "*.crt", "*.csr", "*.p12"});
  ASSERT_EQ(git.wait(30s).value_or(-1), 0) << git.stderr_text();
  EXPECT_EQ(git.stdout_text(), "") << "committed key or certificate material";
}

// ---- systemd ----
TEST(DeploySystemd, OnboardUnitVerifies) {
  const std::string analyze = "/usr/bin/systemd-analyze";
  if (!fs::exists(analyze)) {
    std::cout << "SKIPPED: systemd-analyze not installed (Debian package systemd); see deploy/README.md for the manual check\n";
    GTEST_SKIP() << "systemd-analyze not installed";
  }
  // The unit names the installed paths (/opt/flydar); point them at this build for the check.
  std::string unit = read(kSource + "/deploy/systemd/flydar-onboard.service");
  ASSERT_FALSE(unit.empty());
  unit = std::regex_replace(unit, std::regex("/opt/flydar/bin"), std::string(FLYDAR_BINARY_DIR) + "/bin");
  unit = std::regex_replace(unit, std::regex("/opt/flydar/deploy"), kSource + "/deploy");
  const std::string dir = testing::temp_dir("systemd");
  const std::string file = dir + "/flydar-onboard.service";
  std::ofstream(file) << unit;
  auto v = run(analyze, {"verify", file});
  const auto rc = v.wait(60s);
  const std::string out = v.stdout_text() + v.stderr_text();
  EXPECT_EQ(rc.value_or(-1), 0) << out;
  EXPECT_EQ(out.find("flydar-onboard.service:"), std::string::npos) << "warnings about the unit:\n" << out;
  // A broken unit is caught (the check can fail).
  std::ofstream(file) << std::regex_replace(unit, std::regex("\nExecStart=[^\n]*"), "\nExecStart=/nonexistent/flydar-launch");
  auto bad = run(analyze, {"verify", file});
  EXPECT_NE(bad.wait(60s).value_or(0), 0);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace flydar
