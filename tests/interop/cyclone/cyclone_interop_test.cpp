// Interop: a Cyclone DDS subscriber (C types from Cyclone's idlc on the same idl/ files) receives
// what flydar-contract publishes with Fast DDS; every received digest must equal the published one.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "flydar/testing/process.hpp"

using flydar::testing::bin_path;
using flydar::testing::ChildProcess;
using namespace std::chrono_literals;

namespace {
std::map<std::string, std::string> read_digests(const std::string& path) {
  std::map<std::string, std::string> m;  // "topic index" -> digest
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string topic, index;
    ls >> topic >> index;
    std::string rest;
    std::getline(ls, rest);
    if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
    m[topic + " " + index] = rest;
  }
  return m;
}
}  // namespace

TEST(CycloneInterop, CycloneReceivesEveryTypeFieldForField) {
  const std::string dir = flydar::testing::temp_dir("cyclone");
  const std::string domain = std::to_string(flydar::testing::unique_domain());
  const int count = 5;
  std::map<std::string, std::string> env{{"FLYDAR_DDS_DOMAIN", domain}, {"FLYDAR_LOG_LEVEL", "warn"}};
  ChildProcess sub(bin_path("cyclone-subscriber"), {domain, std::to_string(count), "60", dir + "/cyclone.txt"}, env);
  ASSERT_TRUE(sub.wait_for_output("ready", 20s)) << sub.stderr_text();
  ChildProcess pub(bin_path("flydar-contract"),
                   {"publish", "--count", std::to_string(count), "--wait-s", "40", "--digests", dir + "/fastdds.txt"}, env);
  const auto pub_rc = pub.wait(90s);
  const auto sub_rc = sub.wait(90s);
  ASSERT_TRUE(pub_rc && sub_rc);
  EXPECT_EQ(*pub_rc, 0) << pub.stderr_text();
  ASSERT_EQ(*sub_rc, 0) << sub.stdout_text() << sub.stderr_text();

  const auto published = read_digests(dir + "/fastdds.txt");
  const auto received = read_digests(dir + "/cyclone.txt");
  ASSERT_EQ(published.size(), 10u * count);
  std::set<std::string> topics;
  for (const auto& [key, digest] : received) {
    auto it = published.find(key);
    ASSERT_NE(it, published.end()) << "Cyclone received something never published: " << key;
    EXPECT_EQ(digest, it->second) << key;
    topics.insert(key.substr(0, key.find(' ')));
  }
  EXPECT_EQ(topics.size(), 10u);
  EXPECT_GE(received.size(), 9u * count + 1);  // every stream sample, and at least the newest map
}
