#include "flydar/common/config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace flydar {
namespace {
std::string describe(const std::string& file, const std::string& key, int line, const std::string& what) {
  // Appends only: GCC 12 at -O3 reports a false -Wrestrict on `":" + std::to_string(...)`.
  std::string s = file.empty() ? std::string("<config>") : file;
  if (line > 0) {
    s += ':';
    s += std::to_string(line);
  }
  s += ": ";
  if (!key.empty()) {
    s += "key '";
    s += key;
    s += "' ";
  }
  s += what;
  return s;
}
}  // namespace

ConfigError::ConfigError(std::string file, std::string key, int line, const std::string& what)
    : std::runtime_error(describe(file, key, line, what)), file_(std::move(file)), key_(std::move(key)), line_(line) {}

ConfigMap::ConfigMap() : state_(std::make_shared<State>()) {}

ConfigMap::ConfigMap(std::shared_ptr<State> state, YAML::Node node, std::string prefix)
    : state_(std::move(state)), node_(std::move(node)), prefix_(std::move(prefix)) {}

ConfigMap ConfigMap::from_string(const std::string& yaml_text, const std::string& source_name) {
  auto state = std::make_shared<State>();
  state->file = source_name;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_name, "", e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);  // empty file
  if (!root.IsMap()) throw ConfigError(source_name, "", root.Mark().line + 1, "expected a mapping of keys at top level");
  return ConfigMap(state, root, "");
}

ConfigMap ConfigMap::load_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path, "", 0, "configuration file does not exist");
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path, "", 0, "is a directory, expected a YAML file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", 0, "cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), path);
}

bool ConfigMap::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

int ConfigMap::line_of(const std::string& key) const {
  if (!node_ || !node_.IsMap()) return 0;
  for (const auto& kv : node_) {
    if (kv.first.Scalar() == key) return kv.first.Mark().line + 1;
  }
  return node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0;
}

void ConfigMap::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(state_->file, path_of(key), line_of(key), what);
}

ConfigMap ConfigMap::section(const std::string& key) {
  state_->used.insert(path_of(key));
  YAML::Node child;
  if (has(key)) {
    child = node_[key];
    if (!child.IsMap()) fail(key, "expected a mapping of keys");
  }
  return ConfigMap(state_, child, path_of(key));
}

void ConfigMap::accept(const std::string& key) {
  state_->used.insert(path_of(key));
  state_->whole.insert(path_of(key));
}

void ConfigMap::check_unknown(const YAML::Node& node, const std::string& prefix) const {
  for (const auto& kv : node) {
    const std::string path = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (!state_->used.count(path)) {
      throw ConfigError(state_->file, path, kv.first.Mark().line + 1, "is not a known setting");
    }
    if (kv.second.IsMap()) {
      // A mapping accepted as a whole (accept()) is someone else's to check.
      if (!state_->whole.count(path)) check_unknown(kv.second, path);
    }
  }
}

void ConfigMap::finish() const {
  if (node_ && node_.IsMap()) check_unknown(node_, prefix_);
}

}  // namespace flydar
