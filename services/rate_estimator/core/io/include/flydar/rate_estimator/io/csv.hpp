#pragma once
// Minimal CSV field handling for the project's numeric files (no quoting: none of them need it).
#include <string>
#include <string_view>
#include <vector>

namespace flydar::rate::io {

std::vector<std::string> split_csv(std::string_view line);
// Parses every field as a double (empty -> NaN); false if one is not a number.
bool parse_numbers(const std::vector<std::string>& fields, std::vector<double>& out);

}  // namespace flydar::rate::io
