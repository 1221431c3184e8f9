#include "flydar/laser_gateway/protocol.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace flydar::laser;
using Bytes = std::vector<std::uint8_t>;

TEST(Protocol, RequestsWithoutPayloadAreTwoBytes) {
  EXPECT_EQ(encode_request(Command::Stop), (Bytes{0xA5, 0x25}));
  EXPECT_EQ(encode_request(Command::Reset), (Bytes{0xA5, 0x40}));
  EXPECT_EQ(encode_request(Command::Scan), (Bytes{0xA5, 0x20}));
  EXPECT_EQ(encode_request(Command::GetInfo), (Bytes{0xA5, 0x50}));
  EXPECT_EQ(encode_request(Command::GetHealth), (Bytes{0xA5, 0x52}));
  EXPECT_EQ(encode_request(Command::GetSampleRate), (Bytes{0xA5, 0x59}));
}

TEST(Protocol, ExpressScanCarriesSizePayloadAndXorChecksum) {
  // The protocol document's legacy express request.
  EXPECT_EQ(encode_express_scan(0), (Bytes{0xA5, 0x82, 0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 0x22}));
  // Working mode 2: A5 ^ 82 ^ 05 ^ 02 = 0x20.
  EXPECT_EQ(encode_express_scan(2), (Bytes{0xA5, 0x82, 0x05, 0x02, 0x00, 0x00, 0x00, 0x00, 0x20}));
  // Flags and parameter are little-endian: A5 ^ 82 ^ 05 ^ 03 ^ 01 ^ 34 ^ 12 = 0x34 ^ 0x12 ^ 0x22 ^ 0x03 ^ 0x01.
  const Bytes r = encode_express_scan(3, 0x0001, 0x1234);
  ASSERT_EQ(r.size(), 9u);
  EXPECT_EQ(r[3], 0x03);
  EXPECT_EQ(r[4], 0x01);
  EXPECT_EQ(r[5], 0x00);
  EXPECT_EQ(r[6], 0x34);
  EXPECT_EQ(r[7], 0x12);
  EXPECT_EQ(r[8], static_cast<std::uint8_t>(0xA5 ^ 0x82 ^ 0x05 ^ 0x03 ^ 0x01 ^ 0x34 ^ 0x12));
}

TEST(Protocol, DescriptorsOfTheDocumentDecode) {
  const Bytes scan{0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81};
  auto d = parse_descriptor(scan);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->size, 5u);
  EXPECT_EQ(d->mode, 1);
  EXPECT_EQ(d->type, 0x81);

  const Bytes info{0xA5, 0x5A, 0x14, 0x00, 0x00, 0x00, 0x04};
  d = parse_descriptor(info);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->size, 20u);
  EXPECT_EQ(d->mode, 0);
  EXPECT_EQ(d->type, 0x04);

  const Bytes ultra{0xA5, 0x5A, 0x84, 0x00, 0x00, 0x40, 0x84};
  d = parse_descriptor(ultra);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->size, 132u);
  EXPECT_EQ(d->mode, 1);

  EXPECT_FALSE(parse_descriptor(Bytes{0xA5, 0x5B, 0x05, 0x00, 0x00, 0x40, 0x81}));
  EXPECT_FALSE(parse_descriptor(Bytes{0xA5, 0x5A, 0x05}));
}

TEST(Protocol, DescriptorRoundTripKeeps30BitSizeAnd2BitMode) {
  const Descriptor d{0x3FFFFFFFu, 3, 0x55};
  const auto bytes = encode_descriptor(d);
  const auto back = parse_descriptor(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, d);
}

TEST(Protocol, ExpectedShapes) {
  EXPECT_EQ(expected_shape(0x04)->size, 20u);
  EXPECT_EQ(expected_shape(0x06)->size, 3u);
  EXPECT_EQ(expected_shape(0x15)->size, 4u);
  EXPECT_EQ(expected_shape(0x81)->size, 5u);
  EXPECT_EQ(expected_shape(0x82)->size, 84u);
  EXPECT_EQ(expected_shape(0x84)->size, 132u);
  EXPECT_EQ(expected_shape(0x85)->size, 84u);
  EXPECT_EQ(expected_shape(0x84)->mode, 1);
  EXPECT_FALSE(expected_shape(0x42));
}

TEST(Protocol, DeviceInfoFields) {
  Bytes p{0x61, 0x1D, 0x01, 0x06};
  for (int i = 0; i < 16; ++i) p.push_back(static_cast<std::uint8_t>(0xA0 + i));
  const auto info = parse_device_info(p);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->model, 0x61);
  EXPECT_EQ(info->firmware_major, 1);
  EXPECT_EQ(info->firmware_minor, 29);
  EXPECT_EQ(info->hardware, 6);
  EXPECT_EQ(info->serial_hex(), "A0A1A2A3A4A5A6A7A8A9AAABACADAEAF");
  EXPECT_NE(info->describe().find("firmware 1.29"), std::string::npos);
  p.pop_back();
  EXPECT_FALSE(parse_device_info(p));
}

TEST(Protocol, HealthAndSampleRate) {
  auto h = parse_device_health(Bytes{0x00, 0x00, 0x00});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, HealthStatus::Good);
  h = parse_device_health(Bytes{0x02, 0x34, 0x12});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, HealthStatus::Error);
  EXPECT_EQ(h->error_code, 0x1234);
  EXPECT_FALSE(parse_device_health(Bytes{0x03, 0x00, 0x00}));  // no such status
  EXPECT_FALSE(parse_device_health(Bytes{0x00, 0x00}));

  const auto r = parse_sample_rate(Bytes{0xFA, 0x00, 0x3E, 0x00});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->standard_us, 250);
  EXPECT_EQ(r->express_us, 62);
}
