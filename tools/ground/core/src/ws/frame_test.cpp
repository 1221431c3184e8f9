#include "flydar/ground/ws/frame.hpp"

#include <gtest/gtest.h>

namespace flydar::ground::ws {
namespace {
std::string bytes(std::initializer_list<int> b) {
  std::string s;
  for (int v : b) s += static_cast<char>(v);
  return s;
}
const MaskKey kRfcMask{0x37, 0xfa, 0x21, 0x3d};

std::vector<Message> parse_all(FrameParser& p, std::string_view data, bool byte_by_byte = false) {
  std::vector<Message> out;
  if (byte_by_byte) {
    for (char c : data) {
      p.feed(std::string_view(&c, 1));
      while (auto m = p.next()) out.push_back(*m);
    }
  } else {
    p.feed(data);
    while (auto m = p.next()) out.push_back(*m);
  }
  return out;
}

std::uint16_t error_of(std::string_view data, FrameParser::Side side = FrameParser::Side::Server, std::size_t max = 1 << 20) {
  FrameParser p(side, max);
  parse_all(p, data);
  return p.error_code();
}
}  // namespace

// RFC 6455 section 5.7 examples, byte for byte.
TEST(Frame, EncodesTheRfcExamples) {
  EXPECT_EQ(encode_frame(Opcode::Text, "Hello"), bytes({0x81, 0x05, 0x48, 0x65, 0x6c, 0x6c, 0x6f}));
  EXPECT_EQ(encode_frame(Opcode::Text, "Hello", true, kRfcMask),
            bytes({0x81, 0x85, 0x37, 0xfa, 0x21, 0x3d, 0x7f, 0x9f, 0x4d, 0x51, 0x58}));
  EXPECT_EQ(encode_frame(Opcode::Text, "Hel", false), bytes({0x01, 0x03, 0x48, 0x65, 0x6c}));
  EXPECT_EQ(encode_frame(Opcode::Continuation, "lo"), bytes({0x80, 0x02, 0x6c, 0x6f}));
  EXPECT_EQ(encode_frame(Opcode::Ping, "Hello"), bytes({0x89, 0x05, 0x48, 0x65, 0x6c, 0x6c, 0x6f}));
  EXPECT_EQ(encode_frame(Opcode::Pong, "Hello", true, kRfcMask),
            bytes({0x8a, 0x85, 0x37, 0xfa, 0x21, 0x3d, 0x7f, 0x9f, 0x4d, 0x51, 0x58}));
  EXPECT_EQ(frame_header(Opcode::Binary, 256), bytes({0x82, 0x7E, 0x01, 0x00}));
  EXPECT_EQ(frame_header(Opcode::Binary, 65536), bytes({0x82, 0x7F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00}));
  EXPECT_EQ(frame_header(Opcode::Binary, 125), bytes({0x82, 125}));
  EXPECT_EQ(frame_header(Opcode::Binary, 126), bytes({0x82, 0x7E, 0x00, 126}));
  EXPECT_EQ(frame_header(Opcode::Binary, 65535), bytes({0x82, 0x7E, 0xFF, 0xFF}));
}

TEST(Frame, ParsesTheRfcExamples) {
  FrameParser client(FrameParser::Side::Client, 1 << 20);  // unmasked frames come from a server
  const auto a = parse_all(client, bytes({0x81, 0x05, 0x48, 0x65, 0x6c, 0x6c, 0x6f}));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].opcode, Opcode::Text);
  EXPECT_EQ(a[0].payload, "Hello");

  FrameParser server(FrameParser::Side::Server, 1 << 20);  // masked frames come from a client
  const auto b = parse_all(server, bytes({0x81, 0x85, 0x37, 0xfa, 0x21, 0x3d, 0x7f, 0x9f, 0x4d, 0x51, 0x58}));
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].payload, "Hello");

  // Fragmented "Hel" + "lo", with a ping between the fragments (allowed, section 5.4).
  FrameParser frag(FrameParser::Side::Client, 1 << 20);
  const auto c = parse_all(frag, bytes({0x01, 0x03, 0x48, 0x65, 0x6c, 0x89, 0x01, 0x21, 0x80, 0x02, 0x6c, 0x6f}));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].opcode, Opcode::Ping);
  EXPECT_EQ(c[0].payload, "!");
  EXPECT_EQ(c[1].opcode, Opcode::Text);
  EXPECT_EQ(c[1].payload, "Hello");
}

TEST(Frame, ByteAtATimeGivesTheSameMessages) {
  std::string stream;
  const std::string big(70000, 'z');
  stream += encode_frame(Opcode::Binary, big, true, kRfcMask);
  stream += encode_frame(Opcode::Text, "a", false, kRfcMask);
  stream += encode_frame(Opcode::Continuation, "b", false, kRfcMask);
  stream += encode_frame(Opcode::Continuation, "c", true, kRfcMask);
  stream += encode_frame(Opcode::Close, close_payload(close_code::kNormal, "bye"), true, kRfcMask);
  FrameParser p(FrameParser::Side::Server, 1 << 20);
  const auto msgs = parse_all(p, stream, true);
  ASSERT_EQ(msgs.size(), 3u);
  EXPECT_EQ(msgs[0].opcode, Opcode::Binary);
  EXPECT_EQ(msgs[0].payload, big);
  EXPECT_EQ(msgs[1].payload, "abc");
  EXPECT_EQ(msgs[2].opcode, Opcode::Close);
  EXPECT_EQ(msgs[2].close_code, close_code::kNormal);
  EXPECT_EQ(msgs[2].payload, "bye");
  EXPECT_FALSE(p.failed());
}

TEST(Frame, ProtocolViolationsFailWithTheRightCode) {
  const std::string hello_masked = encode_frame(Opcode::Text, "Hello", true, kRfcMask);
  EXPECT_EQ(error_of(encode_frame(Opcode::Text, "Hello")), close_code::kProtocolError);   // client frame unmasked
  EXPECT_EQ(error_of(hello_masked, FrameParser::Side::Client), close_code::kProtocolError);  // server frame masked
  std::string rsv = hello_masked;
  rsv[0] = static_cast<char>(rsv[0] | 0x40);
  EXPECT_EQ(error_of(rsv), close_code::kProtocolError);
  std::string bad_op = hello_masked;
  bad_op[0] = static_cast<char>(0x83);
  EXPECT_EQ(error_of(bad_op), close_code::kProtocolError);
  EXPECT_EQ(error_of(encode_frame(Opcode::Ping, std::string(126, 'p'), true, kRfcMask)), close_code::kProtocolError);
  EXPECT_EQ(error_of(encode_frame(Opcode::Ping, "p", false, kRfcMask)), close_code::kProtocolError);
  EXPECT_EQ(error_of(encode_frame(Opcode::Continuation, "x", true, kRfcMask)), close_code::kProtocolError);
  EXPECT_EQ(error_of(encode_frame(Opcode::Text, "a", false, kRfcMask) + encode_frame(Opcode::Text, "b", true, kRfcMask)),
            close_code::kProtocolError);
  // Length 5 written in the 16-bit form.
  EXPECT_EQ(error_of(bytes({0x81, 0xFE, 0x00, 0x05, 0, 0, 0, 0, 'a', 'b', 'c', 'd', 'e'})), close_code::kProtocolError);
  // 64-bit length with the top bit set.
  EXPECT_EQ(error_of(bytes({0x82, 0xFF, 0x80, 0, 0, 0, 0, 0, 0, 0})), close_code::kProtocolError);
  // Close with a one-byte payload, and with a code reserved for local use only (1005).
  EXPECT_EQ(error_of(encode_frame(Opcode::Close, "x", true, kRfcMask)), close_code::kProtocolError);
  EXPECT_EQ(error_of(encode_frame(Opcode::Close, close_payload(1005, ""), true, kRfcMask)), close_code::kProtocolError);
}

TEST(Frame, OversizedMessagesFailWith1009) {
  EXPECT_EQ(error_of(encode_frame(Opcode::Binary, std::string(2000, 'x'), true, kRfcMask), FrameParser::Side::Server, 1000),
            close_code::kMessageTooBig);
  // The limit applies to the reassembled message, and is found before the payload arrives.
  const std::string two = encode_frame(Opcode::Binary, std::string(600, 'x'), false, kRfcMask) +
                          encode_frame(Opcode::Continuation, std::string(600, 'x'), true, kRfcMask);
  EXPECT_EQ(error_of(two, FrameParser::Side::Server, 1000), close_code::kMessageTooBig);
  EXPECT_EQ(error_of(frame_header(Opcode::Binary, 5000, true, kRfcMask), FrameParser::Side::Server, 1000),
            close_code::kMessageTooBig);
}

TEST(Frame, TextMustBeUtf8) {
  EXPECT_EQ(error_of(encode_frame(Opcode::Text, "\xC0\xAF", true, kRfcMask)), close_code::kInvalidPayload);
  EXPECT_EQ(error_of(encode_frame(Opcode::Binary, "\xC0\xAF", true, kRfcMask)), 0);  // binary is anything
  // A code point split across fragments is fine.
  FrameParser p(FrameParser::Side::Server, 1 << 20);
  const auto m = parse_all(p, encode_frame(Opcode::Text, "\xCE", false, kRfcMask) + encode_frame(Opcode::Continuation, "\xBA", true, kRfcMask));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].payload, "\xCE\xBA");
}

TEST(Frame, Utf8Validation) {
  EXPECT_TRUE(valid_utf8(""));
  EXPECT_TRUE(valid_utf8("plain"));
  EXPECT_TRUE(valid_utf8("\xCE\xBA\xE1\xBD\xB9\xCF\x83\xCE\xBC\xCE\xB5"));  // kosme, RFC 3629 style sample
  EXPECT_TRUE(valid_utf8("\xF0\x9F\x9A\x81"));                              // U+1F681
  EXPECT_FALSE(valid_utf8("\xC0\xAF"));            // overlong '/'
  EXPECT_FALSE(valid_utf8("\xED\xA0\x80"));        // surrogate U+D800
  EXPECT_FALSE(valid_utf8("\xF4\x90\x80\x80"));    // beyond U+10FFFF
  EXPECT_FALSE(valid_utf8("\xE1\xBD"));            // cut short
  EXPECT_FALSE(valid_utf8("\x80"));                // lone continuation byte
  EXPECT_FALSE(valid_utf8("\xFF"));
}

TEST(Frame, ClosePayloadCarriesCodeAndTruncatedReason) {
  const std::string p = close_payload(close_code::kGoingAway, std::string(200, 'r'));
  ASSERT_EQ(p.size(), 125u);  // a control frame's limit
  EXPECT_EQ(static_cast<std::uint8_t>(p[0]), 0x03);
  EXPECT_EQ(static_cast<std::uint8_t>(p[1]), 0xE9);  // 1001
  // Truncation never splits a UTF-8 sequence.
  std::string kappas;
  for (int i = 0; i < 70; ++i) kappas += "\xCE\xBA";
  EXPECT_TRUE(valid_utf8(close_payload(1000, kappas).substr(2)));
}

}  // namespace flydar::ground::ws
