#pragma once
// Variable expansion for service sets and Fast DDS profile templates (Fast DDS 2.9 XML has none).
//
//   ${NAME}            the value of NAME; an error if NAME is not set
//   ${NAME:-default}   the value of NAME if set and not empty, else `default` (itself expanded)
//   $$                 a literal '$'; a '$' not followed by '{' or '$' stays as it is
//
// Names: letters, digits and '_', not starting with a digit. Values are inserted as they are
// (not expanded again).
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace flydar::launch {

// Returns the value of a variable, or nullopt if it is not set.
using Lookup = std::function<std::optional<std::string>(std::string_view name)>;

class ExpandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Expands `text`; throws ExpandError naming the variable (unset) or the offset (malformed).
std::string expand(std::string_view text, const Lookup& lookup);

// As expand(), but text inside XML comments (<!-- ... -->) is copied as it is, so a profile
// template can document its ${...} fields.
std::string expand_xml(std::string_view text, const Lookup& lookup);

// Looks up the process environment.
std::optional<std::string> environment_lookup(std::string_view name);

}  // namespace flydar::launch
