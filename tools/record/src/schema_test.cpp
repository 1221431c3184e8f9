#include "flydar/record/schema.hpp"

#include <gtest/gtest.h>

#include "flydar/idl/texts.hpp"

namespace flydar::record {
namespace {

TEST(Schema, HexLiteralsBecomeDecimal) {
  EXPECT_EQ(hex_literals_to_decimal("const uint16 A = 0x01C0;  // 0x7"), "const uint16 A = 448;  // 7");
  EXPECT_EQ(hex_literals_to_decimal("x0x10 a_0x1 0x 0xZ 0x1g"), "x0x10 a_0x1 0x 0xZ 0x1g");
  EXPECT_EQ(hex_literals_to_decimal("0xFFFFFFFFFFFFFFFF"), "18446744073709551615");
  EXPECT_EQ(hex_literals_to_decimal("0x1FFFFFFFFFFFFFFFF"), "0x1FFFFFFFFFFFFFFFF");
}

TEST(Schema, EveryContractTypeHasASchemaWithoutHexLiterals) {
  for (const auto& t : idl::all_types()) {
    const std::string s = omgidl_schema_text(t.type_name);
    ASSERT_FALSE(s.empty()) << t.type_name;
    EXPECT_EQ(s.find("0x"), std::string::npos) << t.type_name;
    EXPECT_EQ(s.find("#include"), std::string::npos) << t.type_name;
    const std::string_view short_name = t.type_name.substr(t.type_name.rfind(':') + 1);
    EXPECT_NE(s.find(std::string(short_name)), std::string::npos) << t.type_name;
  }
  EXPECT_NE(omgidl_schema_text("flydar::msg::ImuSample").find("IMU_FRESH_MAG   = 448;"), std::string::npos);
  EXPECT_TRUE(omgidl_schema_text("flydar::msg::Nope").empty());
}

}  // namespace
}  // namespace flydar::record
