// The two-host service sets (deploy/sets/onboard.yaml, ground.yaml) run with DDS Security unless
// told otherwise; the single-host simulator set keeps the plain LAN profile.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "flydar/launch/service_set.hpp"

namespace flydar {
namespace {

std::string template_of(const std::string& set) {
  ::unsetenv("FLYDAR_DDS_TEMPLATE");
  const auto s = launch::load_service_set(std::string(FLYDAR_SOURCE_DIR) + "/deploy/sets/" + set);
  return std::filesystem::path(s.dds_profile_template).filename().string();
}

TEST(SecureByDefault, TwoHostSetsUseTheSecureProfile) {
  EXPECT_EQ(template_of("onboard.yaml"), "secure.xml");
  EXPECT_EQ(template_of("ground.yaml"), "secure.xml");
  EXPECT_EQ(template_of("sim-all.yaml"), "lan.xml");
}

}  // namespace
}  // namespace flydar
