#pragma once
// The MCAP schema of a contract type: encoding "omgidl", name the "::"-scoped type name, data one
// self-contained IDL text (the text idl/ embeds at build time, flydar::idl::text).
//
// One adaptation: hexadecimal integer literals (`const uint16 IMU_FRESH_GYRO = 0x0038;`) are
// rewritten in decimal. OMG IDL allows them, but Foxglove's IDL parser (@foxglove/omgidl-parser
// 1.1, which Foxglove uses to open recordings) rejects them and with it the whole schema; the
// values are unchanged.
#include <string>
#include <string_view>

namespace flydar::record {

inline constexpr std::string_view kSchemaEncoding = "omgidl";
inline constexpr std::string_view kMessageEncoding = "cdr";

// The schema text of `type_name` ("flydar::msg::ImuSample"); empty if the type is unknown.
std::string omgidl_schema_text(std::string_view type_name);

// `idl` with every hexadecimal integer literal written in decimal (comments included).
std::string hex_literals_to_decimal(std::string_view idl);

}  // namespace flydar::record
