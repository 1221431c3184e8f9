#pragma once
// The IDL contract embedded in the binaries: one self-contained OMG IDL text per type, with every
// #include of idl/ inlined once and no preprocessor lines left, so a recording can store it as
// the schema of a channel (MCAP schema encoding "omgidl").
#include <span>
#include <string_view>

namespace flydar::idl {

struct TypeText {
  std::string_view type_name;  // "::"-scoped, e.g. "flydar::msg::ImuSample"
  std::string_view idl_file;   // the idl/ file that defines it, e.g. "Imu.idl"
  std::string_view text;       // flattened IDL text
};

// Every struct and enum of idl/, in file order.
std::span<const TypeText> all_types();

// The flattened text for a type name ("flydar::msg::X"); empty if unknown.
std::string_view text(std::string_view type_name);

}  // namespace flydar::idl
