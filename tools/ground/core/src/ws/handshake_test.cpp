#include "flydar/ground/ws/handshake.hpp"

#include <gtest/gtest.h>

namespace flydar::ground::ws {
namespace {
// The client handshake of RFC 6455 section 1.3 (and 4.1).
const std::string kRfcRequest =
    "GET /chat HTTP/1.1\r\n"
    "Host: server.example.com\r\n"
    "Upgrade: websocket\r\n"
    "Connection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
    "Origin: http://example.com\r\n"
    "Sec-WebSocket-Protocol: chat, superchat\r\n"
    "Sec-WebSocket-Version: 13\r\n"
    "\r\n";

std::string with_header_replaced(const std::string& name, const std::string& line) {
  std::string r = kRfcRequest;
  const auto pos = r.find(name + ":");
  const auto eol = r.find("\r\n", pos);
  return r.replace(pos, eol - pos, line);
}
}  // namespace

TEST(Handshake, AcceptKeyOfTheRfcExample) {
  // RFC 6455 section 1.3: this key gives this accept value.
  EXPECT_EQ(accept_key("dGhlIHNhbXBsZSBub25jZQ=="), "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");
}

TEST(Handshake, ParsesTheRfcRequest) {
  const auto r = parse_handshake(kRfcRequest + "trailing frame bytes");
  ASSERT_EQ(r.status, HandshakeParse::Status::Ok) << r.reason;
  EXPECT_EQ(r.request.path, "/chat");
  EXPECT_EQ(r.request.host, "server.example.com");
  EXPECT_EQ(r.request.key, "dGhlIHNhbXBsZSBub25jZQ==");
  EXPECT_EQ(r.request.protocols, (std::vector<std::string>{"chat", "superchat"}));
  EXPECT_EQ(r.consumed, kRfcRequest.size());
}

TEST(Handshake, ResponseCarriesTheAcceptKeyAndProtocol) {
  const auto r = parse_handshake(kRfcRequest);
  const std::string resp = accept_response(r.request, "chat");
  EXPECT_EQ(resp.rfind("HTTP/1.1 101 Switching Protocols\r\n", 0), 0u);
  EXPECT_NE(resp.find("\r\nSec-WebSocket-Accept: s3pPLMBiTxaQ9kYGzzhZRbK+xOo=\r\n"), std::string::npos);
  EXPECT_NE(resp.find("\r\nUpgrade: websocket\r\n"), std::string::npos);
  EXPECT_NE(resp.find("\r\nSec-WebSocket-Protocol: chat\r\n"), std::string::npos);
  EXPECT_EQ(resp.substr(resp.size() - 4), "\r\n\r\n");
  EXPECT_EQ(accept_response(r.request, "").find("Sec-WebSocket-Protocol"), std::string::npos);
}

TEST(Handshake, HeaderNamesAndTokensAreCaseInsensitive) {
  std::string req = with_header_replaced("Connection", "connection: keep-alive, Upgrade");
  req = req.replace(req.find("Upgrade: websocket"), 18, "UPGRADE: WebSocket");
  const auto r = parse_handshake(req);
  EXPECT_EQ(r.status, HandshakeParse::Status::Ok) << r.reason;
}

TEST(Handshake, WaitsForTheBlankLine) {
  EXPECT_EQ(parse_handshake(kRfcRequest.substr(0, kRfcRequest.size() - 2)).status, HandshakeParse::Status::NeedMore);
  EXPECT_EQ(parse_handshake("").status, HandshakeParse::Status::NeedMore);
}

TEST(Handshake, RejectsWhatIsNotAWebSocketUpgrade) {
  struct Case {
    std::string request;
    int status;
  };
  const std::vector<Case> cases = {
      {"GET / HTTP/1.1\r\nHost: x\r\n\r\n", 400},                                         // plain HTTP
      {with_header_replaced("Upgrade", "Upgrade: h2c"), 400},                             // other upgrade
      {with_header_replaced("Sec-WebSocket-Version", "Sec-WebSocket-Version: 8"), 426},  // old version
      {with_header_replaced("Sec-WebSocket-Key", "Sec-WebSocket-Key: c2hvcnQ="), 400},   // not 16 bytes
      {"POST /chat HTTP/1.1\r\nUpgrade: websocket\r\n\r\n", 405},
      {"GET /chat HTTP/1.0\r\n\r\n", 400},
      {"GARBAGE\r\n\r\n", 400},
      {"GET / HTTP/1.1\r\nno colon here\r\n\r\n", 400},
  };
  for (const auto& c : cases) {
    const auto r = parse_handshake(c.request);
    EXPECT_EQ(r.status, HandshakeParse::Status::Reject) << c.request;
    EXPECT_EQ(r.http_status, c.status) << c.request;
    EXPECT_FALSE(r.reason.empty());
  }
  const auto big = parse_handshake("GET / HTTP/1.1\r\n" + std::string(10000, 'x'), 8192);
  EXPECT_EQ(big.status, HandshakeParse::Status::Reject);
  EXPECT_EQ(big.http_status, 431);
}

TEST(Handshake, RejectResponseIsCompleteHttp) {
  const std::string r = reject_response(426, "Sec-WebSocket-Version 13 required");
  EXPECT_EQ(r.rfind("HTTP/1.1 426 Upgrade Required\r\n", 0), 0u);
  EXPECT_NE(r.find("\r\nSec-WebSocket-Version: 13\r\n"), std::string::npos);
  const auto body = r.substr(r.find("\r\n\r\n") + 4);
  EXPECT_NE(r.find("Content-Length: " + std::to_string(body.size()) + "\r\n"), std::string::npos);
}

}  // namespace flydar::ground::ws
