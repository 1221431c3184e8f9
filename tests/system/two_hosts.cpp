#include "two_hosts.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace flydar::testing {
namespace {

std::string find_tool(const std::string& name) {
  for (const char* dir : {"/usr/sbin/", "/sbin/", "/usr/bin/", "/bin/"}) {
    const std::string p = std::string(dir) + name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  throw std::runtime_error(name + " not found (Debian package: " + (name == "nft" ? "nftables" : "iproute2") + ")");
}

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += " " + a;
  return s;
}

}  // namespace

bool can_make_namespaces() { return ::geteuid() == 0; }

CommandResult run_command(const std::string& exe, const std::vector<std::string>& args,
                          std::chrono::milliseconds timeout) {
  ChildProcess p(exe, args);
  CommandResult r;
  const auto rc = p.wait(timeout);
  r.code = rc ? *rc : p.stop();
  r.output = p.stdout_text() + p.stderr_text();
  return r;
}

TwoHosts::TwoHosts(bool multicast) {
  static std::atomic<int> counter{0};
  remove_stale();
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter);
  const std::string short_tag = std::to_string(::getpid()) + "x" + std::to_string(counter++);
  onboard_ = "fl-on-" + tag;
  ground_ = "fl-gr-" + tag;
  veth_onboard_ = "fo" + short_tag;
  veth_ground_ = "fg" + short_tag;
  dir_ = temp_dir("netns");
  try {
    ip({"netns", "add", onboard_});
    ip({"netns", "add", ground_});
    ip({"link", "add", veth_onboard_, "type", "veth", "peer", "name", veth_ground_});
    ip({"link", "set", veth_onboard_, "netns", onboard_});
    ip({"link", "set", veth_ground_, "netns", ground_});
    for (const auto& [ns, dev, addr] : {std::tuple{onboard_, veth_onboard_, kOnboardAddress},
                                        std::tuple{ground_, veth_ground_, kGroundAddress}}) {
      ip({"-n", ns, "addr", "add", std::string(addr) + "/24", "dev", dev});
      ip({"-n", ns, "link", "set", "lo", "up"});
      ip({"-n", ns, "link", "set", dev, "multicast", multicast ? "on" : "off"});
      ip({"-n", ns, "link", "set", dev, "up"});
      if (multicast) {
        ip({"-n", ns, "route", "add", "224.0.0.0/4", "dev", dev});
      } else {
        nft(ns, "table ip flydar_nomcast {\n  chain out { type filter hook output priority 0; oifname \"" + dev +
                    "\" ip daddr 224.0.0.0/4 counter drop; }\n  chain in { type filter hook input priority 0; iifname \"" +
                    dev + "\" ip daddr 224.0.0.0/4 counter drop; }\n}\n");
      }
    }
  } catch (...) {
    cleanup();
    throw;
  }
}

TwoHosts::~TwoHosts() { cleanup(); }

void TwoHosts::cleanup() {
  // Deleting a namespace removes its veth end (and with it the peer) and its nftables tables.
  static const std::string ip_exe = find_tool("ip");
  for (const auto& ns : {onboard_, ground_}) {
    if (!ns.empty()) run_command(ip_exe, {"netns", "delete", ns});
  }
  onboard_.clear();
  ground_.clear();
  std::error_code ec;
  if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  dir_.clear();
}

void TwoHosts::ip(const std::vector<std::string>& args) const {
  static const std::string exe = find_tool("ip");
  const auto r = run_command(exe, args);
  if (r.code != 0) throw std::runtime_error("ip" + joined(args) + " failed (" + std::to_string(r.code) + "): " + r.output);
}

void TwoHosts::nft(const std::string& ns, const std::string& ruleset) const {
  static const std::string ip_exe = find_tool("ip");
  static const std::string nft_exe = find_tool("nft");
  const std::string file = dir_ + "/rules-" + std::to_string(std::hash<std::string>{}(ruleset)) + ".nft";
  std::ofstream(file) << ruleset;
  const auto r = run_command(ip_exe, {"netns", "exec", ns, nft_exe, "-f", file});
  if (r.code != 0) throw std::runtime_error("nft -f in " + ns + " failed: " + r.output + "\nrules:\n" + ruleset);
}

void TwoHosts::add_loss(const std::string& ns, int percent, Traffic traffic) {
  const std::string dev = veth(ns);
  const std::string match = (traffic == Traffic::UserData ? "udp dport & 1 == 1 " : "") +
                            std::string("numgen random mod 100 < ") + std::to_string(percent) + " counter drop;";
  nft(ns, "table inet flydar_loss {\n  chain in { type filter hook input priority 0; iifname \"" + dev + "\" " + match +
              " }\n  chain out { type filter hook output priority 0; oifname \"" + dev + "\" " + match + " }\n}\n");
}

std::uint64_t TwoHosts::dropped(const std::string& ns, const std::string& table) const {
  static const std::string ip_exe = find_tool("ip");
  static const std::string nft_exe = find_tool("nft");
  std::string family = table == "flydar_nomcast" ? "ip" : "inet";
  const auto r = run_command(ip_exe, {"netns", "exec", ns, nft_exe, "list", "table", family, table});
  if (r.code != 0) throw std::runtime_error("nft list table " + table + " in " + ns + ": " + r.output);
  std::uint64_t total = 0;
  static const std::regex counter("counter packets ([0-9]+)");
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), counter); it != std::sregex_iterator(); ++it) {
    total += std::stoull((*it)[1].str());
  }
  return total;
}

std::unique_ptr<ChildProcess> TwoHosts::spawn(const std::string& ns, const std::string& exe,
                                              const std::vector<std::string>& args,
                                              const std::map<std::string, std::string>& env) const {
  static const std::string ip_exe = find_tool("ip");
  std::vector<std::string> all{"netns", "exec", ns, exe};
  all.insert(all.end(), args.begin(), args.end());
  return std::make_unique<ChildProcess>(ip_exe, all, env);
}

void TwoHosts::remove_stale() {
  static const std::string ip_exe = find_tool("ip");
  const auto r = run_command(ip_exe, {"netns", "list"});
  static const std::regex name("^fl-(on|gr)-([0-9]+)-[0-9]+");
  std::istringstream lines(r.output);
  std::string line;
  while (std::getline(lines, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, name)) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(m[2].str()));
    if (::kill(pid, 0) != 0 && errno == ESRCH) run_command(ip_exe, {"netns", "delete", m[0].str()});
  }
}

}  // namespace flydar::testing
