#pragma once
// YAML configuration, validated once at load.
//
// Every service reads one optional YAML file. A ConfigMap hands values to the service's own
// configuration struct key by key; each read marks the key as known. finish() then rejects any
// key nobody read. Every error (missing file, YAML syntax, wrong type, value out of range, unknown
// key) is a ConfigError naming the file, the dotted key and the line; executables turn it into
// exit code 2.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace flydar {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key, int line, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  int line() const { return line_; }  // 1-based; 0 if unknown

 private:
  std::string file_, key_;
  int line_;
};

class ConfigMap {
 public:
  // An empty map (no file given): every get() leaves its default.
  ConfigMap();
  // Throws ConfigError if the file is missing, unreadable or not a YAML mapping.
  static ConfigMap load_file(const std::string& path);
  static ConfigMap from_string(const std::string& yaml_text, const std::string& source_name = "<string>");

  bool has(const std::string& key) const;

  // Reads `key` into `out` if present (else leaves the default). Wrong type -> ConfigError.
  template <typename T>
  ConfigMap& get(const std::string& key, T& out);
  // As get(), and the value must lie in [lo, hi].
  template <typename T>
  ConfigMap& get(const std::string& key, T& out, T lo, T hi);
  // Reads a string and maps it through `choices`; anything else -> ConfigError listing them.
  template <typename E>
  ConfigMap& get_enum(const std::string& key, E& out, const std::vector<std::pair<std::string, E>>& choices);
  // Throws unless the key is present, then reads it.
  template <typename T>
  ConfigMap& require(const std::string& key, T& out);

  // A nested mapping (an empty map if absent). Its keys are checked by this map's finish().
  ConfigMap section(const std::string& key);
  // Marks a key as known without reading it (e.g. read by another component).
  void accept(const std::string& key);

  // Throws ConfigError for the first key present in the file that nobody read.
  void finish() const;

  const std::string& file() const { return state_->file; }
  std::string path_of(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  // Raises a ConfigError located at `key` (for checks across several keys).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  struct State {
    std::string file;
    std::set<std::string> used;   // dotted paths read
    std::set<std::string> whole;  // dotted paths accepted without checking their sub-keys
  };
  ConfigMap(std::shared_ptr<State> state, YAML::Node node, std::string prefix);
  int line_of(const std::string& key) const;
  void check_unknown(const YAML::Node& node, const std::string& prefix) const;
  template <typename T>
  T convert(const std::string& key, const YAML::Node& value) const;

  std::shared_ptr<State> state_;
  YAML::Node node_;
  std::string prefix_;
};

// ---- implementation of the templates ----
namespace config_detail {
template <typename T>
struct is_vector : std::false_type {};
template <typename T>
struct is_vector<std::vector<T>> : std::true_type {};
}  // namespace config_detail

template <typename T>
T ConfigMap::convert(const std::string& key, const YAML::Node& value) const {
  try {
    if constexpr (config_detail::is_vector<T>::value) {
      if (!value.IsSequence()) fail(key, "expected a list");
      T out;
      for (const auto& item : value) out.push_back(item.as<typename T::value_type>());
      return out;
    } else if constexpr (std::is_same_v<T, bool>) {
      return value.as<bool>();
    } else {
      if (!value.IsScalar()) fail(key, "expected a single value");
      return value.as<T>();
    }
  } catch (const YAML::Exception&) {
    if constexpr (std::is_same_v<T, std::string>) {
      fail(key, "expected a string");
    } else if constexpr (std::is_same_v<T, bool>) {
      fail(key, "expected true or false, got '" + YAML::Dump(value) + "'");
    } else if constexpr (std::is_integral_v<T>) {
      fail(key, "expected an integer" + std::string(std::is_unsigned_v<T> ? " >= 0" : "") + ", got '" +
                    YAML::Dump(value) + "'");
    } else if constexpr (std::is_floating_point_v<T>) {
      fail(key, "expected a number, got '" + YAML::Dump(value) + "'");
    } else {
      fail(key, "has the wrong type ('" + YAML::Dump(value) + "')");
    }
  }
}

template <typename T>
ConfigMap& ConfigMap::get(const std::string& key, T& out) {
  state_->used.insert(path_of(key));
  if (!node_ || !node_.IsMap()) return *this;
  const YAML::Node v = node_[key];
  if (!v.IsDefined() || v.IsNull()) return *this;
  out = convert<T>(key, v);
  return *this;
}

template <typename T>
ConfigMap& ConfigMap::get(const std::string& key, T& out, T lo, T hi) {
  T value = out;
  get(key, value);
  if (!(value >= lo && value <= hi)) {
    fail(key, "must lie in [" + YAML::Dump(YAML::Node(lo)) + ", " + YAML::Dump(YAML::Node(hi)) + "], got " +
                  YAML::Dump(YAML::Node(value)));
  }
  out = value;
  return *this;
}

template <typename E>
ConfigMap& ConfigMap::get_enum(const std::string& key, E& out,
                               const std::vector<std::pair<std::string, E>>& choices) {
  std::string s;
  get(key, s);
  if (s.empty()) return *this;
  for (const auto& [name, value] : choices) {
    if (name == s) {
      out = value;
      return *this;
    }
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c.first;
  fail(key, "must be one of {" + list + "}, got '" + s + "'");
}

template <typename T>
ConfigMap& ConfigMap::require(const std::string& key, T& out) {
  if (!has(key)) fail(key, "is required");
  return get(key, out);
}

}  // namespace flydar
