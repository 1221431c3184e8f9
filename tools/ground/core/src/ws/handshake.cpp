#include "flydar/ground/ws/handshake.hpp"

#include <openssl/sha.h>

#include <algorithm>
#include <cctype>

#include "flydar/ground/base64.hpp"

namespace flydar::ground::ws {
namespace {
constexpr std::string_view kGuid = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11";

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Comma-separated list of tokens (header values such as Connection and Sec-WebSocket-Protocol).
std::vector<std::string> tokens(std::string_view value) {
  std::vector<std::string> out;
  while (!value.empty()) {
    const auto comma = value.find(',');
    const auto item = trim(value.substr(0, comma));
    if (!item.empty()) out.emplace_back(item);
    if (comma == std::string_view::npos) break;
    value.remove_prefix(comma + 1);
  }
  return out;
}

HandshakeParse reject(int status, std::string reason) {
  HandshakeParse r;
  r.status = HandshakeParse::Status::Reject;
  r.http_status = status;
  r.reason = std::move(reason);
  return r;
}

const char* status_text(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 405: return "Method Not Allowed";
    case 426: return "Upgrade Required";
    case 431: return "Request Header Fields Too Large";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}
}  // namespace

std::string accept_key(std::string_view client_key) {
  std::string input(client_key);
  input += kGuid;
  std::uint8_t digest[SHA_DIGEST_LENGTH];
  SHA1(reinterpret_cast<const unsigned char*>(input.data()), input.size(), digest);
  return base64_encode(std::span<const std::uint8_t>(digest, SHA_DIGEST_LENGTH));
}

HandshakeParse parse_handshake(std::string_view buffer, std::size_t max_bytes) {
  const auto end = buffer.find("\r\n\r\n");
  if (end == std::string_view::npos) {
    if (buffer.size() > max_bytes) return reject(431, "request headers too large");
    return {};
  }
  if (end + 4 > max_bytes) return reject(431, "request headers too large");
  std::string_view head = buffer.substr(0, end + 2);  // every line ends with CRLF

  // Request line: METHOD SP TARGET SP HTTP/1.1
  const auto line_end = head.find("\r\n");
  const std::string_view request_line = head.substr(0, line_end);
  head.remove_prefix(line_end + 2);
  const auto sp1 = request_line.find(' ');
  const auto sp2 = request_line.rfind(' ');
  if (sp1 == std::string_view::npos || sp2 == sp1) return reject(400, "malformed request line");
  const std::string_view method = request_line.substr(0, sp1);
  const std::string_view target = request_line.substr(sp1 + 1, sp2 - sp1 - 1);
  const std::string_view version = request_line.substr(sp2 + 1);
  if (version != "HTTP/1.1") return reject(400, "HTTP/1.1 required");
  if (method != "GET") return reject(405, "only GET opens a WebSocket");
  if (target.empty()) return reject(400, "empty request target");

  HandshakeRequest req;
  req.path = std::string(target);
  bool upgrade = false, connection_upgrade = false;
  std::string version_value;
  while (!head.empty()) {
    const auto eol = head.find("\r\n");
    const std::string_view line = head.substr(0, eol);
    head.remove_prefix(eol + 2);
    const auto colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0) return reject(400, "malformed header line");
    const std::string name = lower(line.substr(0, colon));
    const std::string_view value = trim(line.substr(colon + 1));
    if (name == "upgrade") {
      for (const auto& t : tokens(value)) upgrade = upgrade || lower(t) == "websocket";
    } else if (name == "connection") {
      for (const auto& t : tokens(value)) connection_upgrade = connection_upgrade || lower(t) == "upgrade";
    } else if (name == "sec-websocket-key") {
      req.key = std::string(value);
    } else if (name == "sec-websocket-version") {
      version_value = std::string(value);
    } else if (name == "sec-websocket-protocol") {
      for (auto& t : tokens(value)) req.protocols.push_back(std::move(t));
    } else if (name == "host") {
      req.host = std::string(value);
    }
  }
  if (!upgrade || !connection_upgrade) return reject(400, "not a WebSocket upgrade request (this is a Foxglove WebSocket server)");
  if (version_value != "13") return reject(426, "Sec-WebSocket-Version 13 required");
  const auto key_bytes = base64_decode(req.key);
  if (!key_bytes || key_bytes->size() != 16) return reject(400, "Sec-WebSocket-Key must be base64 of 16 bytes");

  HandshakeParse ok;
  ok.status = HandshakeParse::Status::Ok;
  ok.request = std::move(req);
  ok.consumed = end + 4;
  return ok;
}

std::string accept_response(const HandshakeRequest& request, std::string_view protocol) {
  std::string r = "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n";
  r += "Sec-WebSocket-Accept: " + accept_key(request.key) + "\r\n";
  if (!protocol.empty()) r += "Sec-WebSocket-Protocol: " + std::string(protocol) + "\r\n";
  r += "\r\n";
  return r;
}

std::string reject_response(int http_status, std::string_view reason) {
  std::string body(reason);
  body += "\n";
  std::string r = "HTTP/1.1 " + std::to_string(http_status) + " " + status_text(http_status) + "\r\n";
  if (http_status == 426) r += "Sec-WebSocket-Version: 13\r\n";
  r += "Content-Type: text/plain\r\nContent-Length: " + std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n";
  r += body;
  return r;
}

}  // namespace flydar::ground::ws
