// Two separate processes exchange every contract type over Fast DDS on loopback; the subscriber
// compares every field against the sample it regenerates from the index.
#include <gtest/gtest.h>

#include "flydar/testing/process.hpp"

using flydar::testing::bin_path;
using flydar::testing::ChildProcess;
using namespace std::chrono_literals;

namespace {
std::map<std::string, std::string> env() {
  return {{"FLYDAR_DDS_DOMAIN", std::to_string(flydar::testing::unique_domain())}, {"FLYDAR_LOG_LEVEL", "warn"}};
}
}  // namespace

TEST(ContractTwoProcess, EveryTypeArrivesEqual) {
  ChildProcess sub(bin_path("flydar-contract"), {"subscribe", "--count", "8", "--timeout-s", "40"}, env());
  ChildProcess pub(bin_path("flydar-contract"), {"publish", "--count", "8", "--period-ms", "5"}, env());
  const auto pub_rc = pub.wait(60s);
  const auto sub_rc = sub.wait(60s);
  ASSERT_TRUE(pub_rc.has_value());
  ASSERT_TRUE(sub_rc.has_value());
  EXPECT_EQ(*pub_rc, 0) << pub.stderr_text();
  EXPECT_EQ(*sub_rc, 0) << sub.stdout_text() << sub.stderr_text();
  const std::string out = sub.stdout_text();
  EXPECT_NE(out.find("every type arrived complete and equal"), std::string::npos) << out;
  EXPECT_EQ(out.find("MISMATCH"), std::string::npos) << out;
  for (const char* topic : {"flydar/imu", "flydar/rate", "flydar/laser", "flydar/scan", "flydar/pose", "flydar/map",
                            "flydar/health", "flydar/truth/rate", "flydar/truth/pose", "flydar/truth/laser"}) {
    EXPECT_NE(out.find(std::string("  ") + topic + ": "), std::string::npos) << topic;
  }
}

TEST(ContractTwoProcess, SubscriberReportsIncompleteWhenNothingArrives) {
  ChildProcess sub(bin_path("flydar-contract"), {"subscribe", "--count", "2", "--timeout-s", "1"}, env());
  const auto rc = sub.wait(20s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1);
  EXPECT_NE(sub.stdout_text().find("INCOMPLETE"), std::string::npos);
}

TEST(ContractTwoProcess, BadUsageExitsTwo) {
  ChildProcess a(bin_path("flydar-contract"), {"publish", "--count", "0"}, env());
  EXPECT_EQ(a.wait(10s).value_or(-1), 2);
  ChildProcess b(bin_path("flydar-contract"), {"--dds-profile", "/nonexistent.xml", "subscribe"}, env());
  EXPECT_EQ(b.wait(10s).value_or(-1), 2);  // configuration error naming the missing file
  EXPECT_NE(b.stderr_text().find("/nonexistent.xml"), std::string::npos);
}
