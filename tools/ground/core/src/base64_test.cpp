#include "flydar/ground/base64.hpp"

#include <gtest/gtest.h>

namespace flydar::ground {

// RFC 4648 section 10 test vectors.
TEST(Base64, EncodesTheRfcVectors) {
  EXPECT_EQ(base64_encode(std::string_view("")), "");
  EXPECT_EQ(base64_encode(std::string_view("f")), "Zg==");
  EXPECT_EQ(base64_encode(std::string_view("fo")), "Zm8=");
  EXPECT_EQ(base64_encode(std::string_view("foo")), "Zm9v");
  EXPECT_EQ(base64_encode(std::string_view("foob")), "Zm9vYg==");
  EXPECT_EQ(base64_encode(std::string_view("fooba")), "Zm9vYmE=");
  EXPECT_EQ(base64_encode(std::string_view("foobar")), "Zm9vYmFy");
}

TEST(Base64, DecodesWhatItEncodes) {
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[std::size_t(i)] = static_cast<std::uint8_t>(i);
  for (std::size_t n = 0; n <= all.size(); n += 37) {
    const std::vector<std::uint8_t> part(all.begin(), all.begin() + static_cast<long>(n));
    const auto back = base64_decode(base64_encode(part));
    ASSERT_TRUE(back.has_value()) << n;
    EXPECT_EQ(*back, part);
  }
  EXPECT_EQ(base64_decode("Zm9vYmE="), (std::vector<std::uint8_t>{'f', 'o', 'o', 'b', 'a'}));
}

TEST(Base64, RejectsMalformedText) {
  EXPECT_FALSE(base64_decode("Zm9").has_value());       // length not a multiple of 4
  EXPECT_FALSE(base64_decode("Zm9v!A==").has_value());  // stray character
  EXPECT_FALSE(base64_decode("Z=9v").has_value());      // padding inside
  EXPECT_FALSE(base64_decode("Zg==Zm9v").has_value());  // data after padding
}

}  // namespace flydar::ground
