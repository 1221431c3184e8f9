#include "flydar/record/schema.hpp"

#include <cctype>

#include "flydar/idl/texts.hpp"

namespace flydar::record {
namespace {
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
}  // namespace

std::string hex_literals_to_decimal(std::string_view idl) {
  std::string out;
  out.reserve(idl.size());
  for (std::size_t i = 0; i < idl.size();) {
    const bool starts = idl[i] == '0' && i + 2 < idl.size() && (idl[i + 1] == 'x' || idl[i + 1] == 'X') &&
                        std::isxdigit(static_cast<unsigned char>(idl[i + 2])) && (i == 0 || !ident_char(idl[i - 1]));
    if (!starts) {
      out += idl[i++];
      continue;
    }
    std::size_t j = i + 2;
    unsigned long long v = 0;
    bool overflow = false;
    while (j < idl.size() && std::isxdigit(static_cast<unsigned char>(idl[j]))) {
      const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(idl[j])));
      overflow = overflow || v > (~0ull >> 4);
      v = v * 16 + static_cast<unsigned long long>(c <= '9' ? c - '0' : c - 'a' + 10);
      ++j;
    }
    if (overflow || (j < idl.size() && ident_char(idl[j]))) {  // not a plain literal: keep as is
      out.append(idl.substr(i, j - i));
    } else {
      out += std::to_string(v);
    }
    i = j;
  }
  return out;
}

std::string omgidl_schema_text(std::string_view type_name) {
  const std::string_view text = idl::text(type_name);
  return text.empty() ? std::string() : hex_literals_to_decimal(text);
}

}  // namespace flydar::record
