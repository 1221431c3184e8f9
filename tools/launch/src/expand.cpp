#include "flydar/launch/expand.hpp"

#include <cctype>
#include <cstdlib>

namespace flydar::launch {
namespace {

bool name_char(char c, bool first) {
  const auto u = static_cast<unsigned char>(c);
  return c == '_' || std::isalpha(u) || (!first && std::isdigit(u));
}

// Index of the '}' closing the '${' at `open` (nested ${...} in a default are skipped).
std::size_t closing_brace(std::string_view text, std::size_t open) {
  int depth = 0;
  for (std::size_t i = open; i < text.size(); ++i) {
    if (text[i] == '$' && i + 1 < text.size() && text[i + 1] == '{') {
      ++depth;
      ++i;
    } else if (text[i] == '}') {
      if (--depth == 0) return i;
    }
  }
  throw ExpandError("unterminated '${' at offset " + std::to_string(open));
}

}  // namespace

std::string expand(std::string_view text, const Lookup& lookup) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c != '$' || i + 1 >= text.size()) {
      out += c;
      continue;
    }
    if (text[i + 1] == '$') {
      out += '$';
      ++i;
      continue;
    }
    if (text[i + 1] != '{') {
      out += c;
      continue;
    }
    const std::size_t close = closing_brace(text, i);
    const std::string_view body = text.substr(i + 2, close - i - 2);
    std::size_t n = 0;
    while (n < body.size() && name_char(body[n], n == 0)) ++n;
    const std::string_view name = body.substr(0, n);
    if (name.empty()) throw ExpandError("'${" + std::string(body) + "}' at offset " + std::to_string(i) + " has no variable name");
    const std::string_view rest = body.substr(n);
    const std::optional<std::string> value = lookup(name);
    if (rest.empty()) {
      if (!value) throw ExpandError("variable " + std::string(name) + " is not set");
      out += *value;
    } else if (rest.substr(0, 2) == ":-") {
      out += (value && !value->empty()) ? *value : expand(rest.substr(2), lookup);
    } else {
      throw ExpandError("'${" + std::string(body) + "}' at offset " + std::to_string(i) +
                        ": expected ${NAME} or ${NAME:-default}");
    }
    i = close;
  }
  return out;
}

std::string expand_xml(std::string_view text, const Lookup& lookup) {
  std::string out;
  while (!text.empty()) {
    const std::size_t open = text.find("<!--");
    if (open == std::string_view::npos) {
      out += expand(text, lookup);
      break;
    }
    out += expand(text.substr(0, open), lookup);
    std::size_t close = text.find("-->", open + 4);
    close = close == std::string_view::npos ? text.size() : close + 3;
    out += text.substr(open, close - open);
    text.remove_prefix(close);
  }
  return out;
}

std::optional<std::string> environment_lookup(std::string_view name) {
  const char* v = std::getenv(std::string(name).c_str());
  if (!v) return std::nullopt;
  return std::string(v);
}

}  // namespace flydar::launch
