#include "flydar/launch/service_set.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "flydar/common/config.hpp"

namespace flydar::launch {
namespace fs = std::filesystem;

Lookup chain(std::vector<std::pair<std::string, std::string>> vars, Lookup next) {
  return [vars = std::move(vars), next = std::move(next)](std::string_view name) -> std::optional<std::string> {
    for (const auto& [k, v] : vars) {
      if (k == name) return v;
    }
    return next ? next(name) : std::nullopt;
  };
}

namespace {

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// Keys and scalar values of a mapping of strings, in file order.
std::vector<std::pair<std::string, std::string>> string_map(const YAML::Node& node, const std::string& file,
                                                            const std::string& key) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!node || node.IsNull()) return out;
  if (!node.IsMap()) throw ConfigError(file, key, line_of(node), "expected a mapping of NAME: value");
  for (const auto& kv : node) {
    const std::string k = kv.first.Scalar();
    if (!kv.second.IsScalar()) throw ConfigError(file, key + "." + k, line_of(kv.second), "expected a single value");
    out.emplace_back(k, kv.second.Scalar());
  }
  return out;
}

struct Expander {
  std::string file;
  Lookup lookup;
  std::string operator()(const std::string& text, const std::string& key, int line) const {
    try {
      return expand(text, lookup);
    } catch (const ExpandError& e) {
      throw ConfigError(file, key, line, e.what());
    }
  }
};

bool parse_bool(const std::string& s, bool& out) {
  if (s == "true" || s == "yes" || s == "on" || s == "1") out = true;
  else if (s == "false" || s == "no" || s == "off" || s == "0") out = false;
  else return false;
  return true;
}

struct Parsed {
  ServiceSpec spec;
  bool enabled = true;
  int line = 0;
  std::vector<std::string> after_all;  // as written
};

Parsed parse_service(ConfigMap& services, const YAML::Node& raw, const std::string& name, const ServiceSet& set,
                     const Lookup& base) {
  Parsed p;
  ServiceSpec& s = p.spec;
  s.name = name;
  const std::string key = "services." + name;
  p.line = line_of(raw);
  if (!raw.IsMap()) throw ConfigError(set.file, key, p.line, "expected a mapping of keys");
  ConfigMap c = services.section(name);

  c.get("identity", s.identity);
  if (s.identity.empty()) s.identity = name;
  auto at = [&](const char* k) {
    const YAML::Node n = raw[k];
    return n ? line_of(n) : p.line;
  };
  const Lookup lookup = chain({{"SERVICE", name}, {"FLYDAR_SERVICE", s.identity}}, base);
  std::string enabled = "true";
  c.get("enabled", enabled);
  enabled = Expander{set.file, lookup}(enabled, key + ".enabled", at("enabled"));
  if (!parse_bool(enabled, p.enabled)) c.fail("enabled", "expected true or false, got '" + enabled + "'");
  // A disabled service is still checked, but the variables only it needs may be unset.
  const Lookup lenient = [lookup](std::string_view n) -> std::optional<std::string> {
    return lookup(n).value_or(std::string());
  };
  const Expander ex{set.file, p.enabled ? lookup : lenient};

  c.require("executable", s.executable);
  s.executable = ex(s.executable, key + ".executable", at("executable"));
  if (s.executable.empty()) c.fail("executable", "must not be empty");
  c.get("args", s.args);
  for (auto& a : s.args) a = ex(a, key + ".args", at("args"));
  c.accept("env");
  for (auto& [k, v] : string_map(raw["env"], set.file, key + ".env")) {
    s.env.emplace_back(k, ex(v, key + ".env." + k, at("env")));
  }
  c.get("after", p.after_all);
  c.get("ready_s", s.ready_s, 0.0, 600.0);

  std::string mode = to_string(s.restart.mode);
  c.get("restart", mode);
  if (!parse_restart_mode(mode, s.restart.mode)) c.fail("restart", "must be one of {never, on-failure, always}, got '" + mode + "'");
  c.get("max_restarts", s.restart.max_restarts, 0, 1000000);
  c.get("backoff_initial_s", s.restart.backoff_initial_s, 0.0, 3600.0);
  c.get("backoff_factor", s.restart.backoff_factor, 1.0, 10.0);
  c.get("backoff_max_s", s.restart.backoff_max_s, 0.0, 3600.0);
  c.get("healthy_run_s", s.restart.healthy_run_s, 0.0, 86400.0);

  s.log_file = name + ".log";
  c.get("log", s.log_file);
  s.log_file = ex(s.log_file, key + ".log", at("log"));
  c.get("use_dds_profile", s.use_dds_profile);
  c.get("stop_set_on_exit", s.stop_set_on_exit);
  c.get("stop_grace_s", s.stop_grace_s, 0.0, 600.0);

  return p;
}

// Kahn's algorithm; among the services ready to start, the one earliest in the file goes first.
std::vector<ServiceSpec> start_order(std::vector<Parsed>& parsed, const std::string& file) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < parsed.size(); ++i) index[parsed[i].spec.name] = i;
  std::vector<std::set<std::size_t>> waits(parsed.size());
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    for (const auto& d : parsed[i].spec.after) {
      if (d == parsed[i].spec.name)
        throw ConfigError(file, "services." + d + ".after", parsed[i].line, "a service cannot wait for itself");
      waits[i].insert(index.at(d));
    }
  }
  std::vector<ServiceSpec> out;
  std::vector<bool> done(parsed.size(), false);
  while (out.size() < parsed.size()) {
    bool progressed = false;
    for (std::size_t i = 0; i < parsed.size(); ++i) {
      if (done[i]) continue;
      const bool ready = std::all_of(waits[i].begin(), waits[i].end(), [&](std::size_t d) { return done[d]; });
      if (!ready) continue;
      done[i] = true;
      out.push_back(parsed[i].spec);
      progressed = true;
      break;
    }
    if (!progressed) {
      std::string cycle;
      for (std::size_t i = 0; i < parsed.size(); ++i) {
        if (!done[i]) cycle += (cycle.empty() ? "" : ", ") + parsed[i].spec.name;
      }
      throw ConfigError(file, "services", 0, "the 'after' dependencies form a cycle among: " + cycle);
    }
  }
  return out;
}

}  // namespace

ServiceSet parse_service_set(const std::string& yaml_text, const std::string& source_name, const std::string& set_dir,
                             const Lookup& extra) {
  ConfigMap root = ConfigMap::from_string(yaml_text, source_name);
  const YAML::Node raw = YAML::Load(yaml_text);  // same text: parses, ConfigMap checked the syntax
  ServiceSet set;
  set.file = source_name;
  set.dir = set_dir;
  root.require("name", set.name);
  root.accept("vars");
  // vars: defaults, each expanded in file order (it may use SET_DIR, the environment and the vars
  // above it); the caller's variables and the environment win over them.
  auto vars = std::make_shared<std::vector<std::pair<std::string, std::string>>>();
  const Lookup outside = [extra](std::string_view name) -> std::optional<std::string> {
    if (extra) {
      if (auto v = extra(name)) return v;
    }
    return environment_lookup(name);
  };
  const Lookup base = chain({{"SET_DIR", set_dir}, {"SET_NAME", set.name}},
                            [outside, vars](std::string_view name) -> std::optional<std::string> {
                              if (auto v = outside(name)) return v;
                              for (const auto& [k, v] : *vars) {
                                if (k == name) return v;
                              }
                              return std::nullopt;
                            });
  if (raw["vars"] && raw["vars"].IsMap()) {
    for (const auto& [k, v] : string_map(raw["vars"], source_name, "vars")) {
      vars->emplace_back(k, Expander{source_name, base}(v, "vars." + k, line_of(raw["vars"][k])));
    }
  } else {
    string_map(raw["vars"], source_name, "vars");  // reports a wrong type
  }
  const Expander ex{source_name, base};

  ConfigMap dds = root.section("dds");
  dds.get("profile_template", set.dds_profile_template);
  if (!set.dds_profile_template.empty()) {
    const int line = raw["dds"]["profile_template"] ? line_of(raw["dds"]["profile_template"]) : 0;
    set.dds_profile_template = ex(set.dds_profile_template, "dds.profile_template", line);
    fs::path p(set.dds_profile_template);
    if (p.is_relative()) p = fs::path(set_dir) / p;
    set.dds_profile_template = p.lexically_normal().string();
  }
  root.get("stop_grace_s", set.stop_grace_s, 0.0, 600.0);

  if (!root.has("services")) root.fail("services", "is required (a mapping of service name to its entry)");
  ConfigMap services = root.section("services");
  std::vector<Parsed> parsed;
  for (const auto& kv : raw["services"]) {
    const std::string name = kv.first.Scalar();
    if (name.empty() || name.find_first_of(" /\t") != std::string::npos)
      throw ConfigError(source_name, "services." + name, line_of(kv.first), "service names are one word without '/'");
    Parsed p = parse_service(services, kv.second, name, set, base);
    if (p.enabled) {
      parsed.push_back(std::move(p));
    } else {
      set.disabled.push_back(name);
    }
  }
  root.finish();
  if (parsed.empty()) throw ConfigError(source_name, "services", 0, "no enabled service");

  // Dependencies: every name must exist; one on a disabled service is dropped.
  std::set<std::string> enabled;
  for (const auto& p : parsed) enabled.insert(p.spec.name);
  for (auto& p : parsed) {
    for (const auto& d : p.after_all) {
      if (enabled.count(d)) {
        p.spec.after.push_back(d);
      } else if (std::find(set.disabled.begin(), set.disabled.end(), d) == set.disabled.end()) {
        throw ConfigError(source_name, "services." + p.spec.name + ".after", p.line, "unknown service '" + d + "'");
      }
    }
  }
  set.services = start_order(parsed, source_name);
  return set;
}

ServiceSet load_service_set(const std::string& path, const Lookup& extra) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ConfigError(path, "", 0, "service set file does not exist");
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", 0, "cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string dir = fs::absolute(fs::path(path)).parent_path().lexically_normal().string();
  return parse_service_set(ss.str(), path, dir, extra);
}

}  // namespace flydar::launch
