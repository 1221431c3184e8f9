#pragma once
// The WebSocket opening handshake, server side (RFC 6455 section 4.2): parse the client's HTTP/1.1
// Upgrade request, answer 101 Switching Protocols with Sec-WebSocket-Accept =
// base64(SHA-1(key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11")), or reject it with an HTTP error.
// Pure functions on strings; the socket side is ws/server.hpp.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flydar::ground::ws {

// base64(SHA-1(client_key + RFC 6455 GUID)).
std::string accept_key(std::string_view client_key);

struct HandshakeRequest {
  std::string path;                    // request target, e.g. "/"
  std::string key;                     // Sec-WebSocket-Key (base64 of 16 bytes)
  std::vector<std::string> protocols;  // Sec-WebSocket-Protocol, in the client's order
  std::string host;
};

struct HandshakeParse {
  enum class Status { NeedMore, Ok, Reject };
  Status status = Status::NeedMore;
  HandshakeRequest request;   // when Ok
  std::size_t consumed = 0;   // bytes of the request (through the blank line), when Ok
  int http_status = 0;        // when Reject: 400, 405, 426, 431
  std::string reason;         // when Reject: what was wrong (sent in the response body)
};

// Parses the request at the start of `buffer`. NeedMore until the blank line arrives (Reject with
// 431 if it has not within max_bytes).
HandshakeParse parse_handshake(std::string_view buffer, std::size_t max_bytes = 8192);

// "HTTP/1.1 101 Switching Protocols" with the accept key and, if not empty, the chosen subprotocol.
std::string accept_response(const HandshakeRequest& request, std::string_view protocol);
// An HTTP error response with a plain-text body (426 also names the supported version 13).
std::string reject_response(int http_status, std::string_view reason);

}  // namespace flydar::ground::ws
