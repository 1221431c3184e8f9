#include "flydar/ground/ws/frame.hpp"

namespace flydar::ground::ws {

std::string frame_header(Opcode opcode, std::size_t payload_size, bool fin, const std::optional<MaskKey>& mask) {
  std::string h;
  h.reserve(14);
  h += static_cast<char>((fin ? 0x80 : 0x00) | static_cast<std::uint8_t>(opcode));
  const std::uint8_t mask_bit = mask ? 0x80 : 0x00;
  if (payload_size <= 125) {
    h += static_cast<char>(mask_bit | payload_size);
  } else if (payload_size <= 0xFFFF) {
    h += static_cast<char>(mask_bit | 126);
    h += static_cast<char>((payload_size >> 8) & 0xFF);
    h += static_cast<char>(payload_size & 0xFF);
  } else {
    h += static_cast<char>(mask_bit | 127);
    for (int shift = 56; shift >= 0; shift -= 8) h += static_cast<char>((std::uint64_t(payload_size) >> shift) & 0xFF);
  }
  if (mask) h.append(reinterpret_cast<const char*>(mask->data()), 4);
  return h;
}

void apply_mask(char* data, std::size_t size, const MaskKey& key, std::size_t offset) {
  for (std::size_t i = 0; i < size; ++i) data[i] = static_cast<char>(data[i] ^ static_cast<char>(key[(i + offset) & 3]));
}

std::string encode_frame(Opcode opcode, std::string_view payload, bool fin, const std::optional<MaskKey>& mask) {
  std::string f = frame_header(opcode, payload.size(), fin, mask);
  const std::size_t start = f.size();
  f.append(payload);
  if (mask) apply_mask(f.data() + start, payload.size(), *mask);
  return f;
}

std::string close_payload(std::uint16_t code, std::string_view reason) {
  std::string p;
  p += static_cast<char>(code >> 8);
  p += static_cast<char>(code & 0xFF);
  std::string_view r = reason.substr(0, 123);
  // Never cut a UTF-8 sequence in half.
  while (!r.empty() && !valid_utf8(r)) r.remove_suffix(1);
  p.append(r);
  return p;
}

bool valid_utf8(std::string_view text) {
  std::size_t i = 0;
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[k]); };
  while (i < text.size()) {
    const std::uint8_t c = byte(i);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n;
    std::uint32_t cp;
    if ((c & 0xE0) == 0xC0) {
      n = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + n >= text.size()) return false;  // sequence cut short
    for (std::size_t k = 1; k <= n; ++k) {
      const std::uint8_t d = byte(i + k);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    // Overlong forms, surrogates and code points beyond U+10FFFF are invalid.
    if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000)) return false;
    if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

std::optional<Message> FrameParser::fail(std::uint16_t code, std::string what) {
  error_code_ = code;
  error_ = std::move(what);
  return std::nullopt;
}

std::optional<Message> FrameParser::next() {
  while (!failed()) {
    const std::size_t avail = buffer_.size() - pos_;
    if (avail < 2) break;
    const auto* p = reinterpret_cast<const std::uint8_t*>(buffer_.data() + pos_);
    const bool fin = (p[0] & 0x80) != 0;
    if ((p[0] & 0x70) != 0) return fail(close_code::kProtocolError, "reserved bits set without an extension");
    const std::uint8_t op = p[0] & 0x0F;
    const bool masked = (p[1] & 0x80) != 0;
    std::uint64_t len = p[1] & 0x7F;
    std::size_t header = 2;
    if (len == 126) {
      if (avail < 4) break;
      len = (std::uint64_t{p[2]} << 8) | p[3];
      header = 4;
      if (len < 126) return fail(close_code::kProtocolError, "non-minimal payload length");
    } else if (len == 127) {
      if (avail < 10) break;
      len = 0;
      for (int k = 0; k < 8; ++k) len = (len << 8) | p[2 + k];
      header = 10;
      if (len >> 63) return fail(close_code::kProtocolError, "payload length with the top bit set");
      if (len <= 0xFFFF) return fail(close_code::kProtocolError, "non-minimal payload length");
    }
    if (side_ == Side::Server && !masked) return fail(close_code::kProtocolError, "client frame not masked");
    if (side_ == Side::Client && masked) return fail(close_code::kProtocolError, "server frame masked");
    const bool control = (op & 0x08) != 0;
    if (op != 0x0 && op != 0x1 && op != 0x2 && op != 0x8 && op != 0x9 && op != 0xA) {
      return fail(close_code::kProtocolError, "unknown opcode " + std::to_string(op));
    }
    if (control && (!fin || len > 125)) return fail(close_code::kProtocolError, "fragmented or oversized control frame");
    if (!control && len > max_message_) return fail(close_code::kMessageTooBig, "message larger than " + std::to_string(max_message_) + " bytes");
    if (!control) {
      if (op == 0x0 && !in_message_) return fail(close_code::kProtocolError, "continuation frame outside a message");
      if (op != 0x0 && in_message_) return fail(close_code::kProtocolError, "new data frame inside a fragmented message");
      if (message_.size() + len > max_message_) return fail(close_code::kMessageTooBig, "message larger than " + std::to_string(max_message_) + " bytes");
    }
    const std::size_t mask_bytes = masked ? 4 : 0;
    if (avail < header + mask_bytes + len) break;
    MaskKey key{};
    if (masked) {
      for (int k = 0; k < 4; ++k) key[std::size_t(k)] = p[header + std::size_t(k)];
    }
    std::string payload = buffer_.substr(pos_ + header + mask_bytes, len);
    if (masked) apply_mask(payload.data(), payload.size(), key);
    pos_ += header + mask_bytes + len;
    if (pos_ > 65536 && pos_ * 2 > buffer_.size()) {  // drop consumed bytes now and then
      buffer_.erase(0, pos_);
      pos_ = 0;
    }

    if (control) {
      Message m;
      m.opcode = static_cast<Opcode>(op);
      if (m.opcode == Opcode::Close) {
        if (payload.size() == 1) return fail(close_code::kProtocolError, "close payload of one byte");
        if (payload.size() >= 2) {
          m.close_code = static_cast<std::uint16_t>((std::uint8_t(payload[0]) << 8) | std::uint8_t(payload[1]));
          const auto c = m.close_code;
          const bool valid = (c >= 1000 && c <= 1003) || (c >= 1007 && c <= 1011) || (c >= 3000 && c <= 4999);
          if (!valid) return fail(close_code::kProtocolError, "invalid close code " + std::to_string(c));
          payload.erase(0, 2);
          if (!valid_utf8(payload)) return fail(close_code::kInvalidPayload, "close reason not UTF-8");
        } else {
          m.close_code = 1005;  // no status received
        }
      }
      m.payload = std::move(payload);
      return m;
    }
    if (op != 0x0) {
      in_message_ = true;
      message_opcode_ = static_cast<Opcode>(op);
      message_.clear();
    }
    message_ += payload;
    if (!fin) continue;
    in_message_ = false;
    Message m;
    m.opcode = message_opcode_;
    m.payload = std::move(message_);
    message_.clear();
    if (m.opcode == Opcode::Text && !valid_utf8(m.payload)) return fail(close_code::kInvalidPayload, "text message not UTF-8");
    return m;
  }
  if (pos_ == buffer_.size()) {
    buffer_.clear();
    pos_ = 0;
  }
  return std::nullopt;
}

}  // namespace flydar::ground::ws
