#pragma once
// Two hosts on one machine: two Linux network namespaces joined by a veth pair, for system tests.
//
//   onboard namespace  fl-on-<pid>-<n>   veth fo<pid>x<n>   10.77.0.1/24
//   ground namespace   fl-gr-<pid>-<n>   veth fg<pid>x<n>   10.77.0.2/24
//
// The addresses exist inside those namespaces only. Multicast (simple DDS discovery) is routed over
// the veth unless the pair is made without it; then the veth has multicast off and an nftables
// rule drops (and counts) any multicast packet on it. Packet loss is added with nftables
// (`numgen random mod 100 < P drop`; the kernel here has no netem). The destructor deletes both
// namespaces, which removes the veth pair and every nftables table in them, also when a test
// failed; namespaces left by a killed test process are removed by the next one.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flydar/testing/process.hpp"

namespace flydar::testing {

// True if this process may create network namespaces (root).
bool can_make_namespaces();

// Runs a command to completion (full path to the executable); its exit code and stdout+stderr.
struct CommandResult {
  int code = -1;
  std::string output;
};
CommandResult run_command(const std::string& exe, const std::vector<std::string>& args,
                          std::chrono::milliseconds timeout = std::chrono::seconds(20));

class TwoHosts {
 public:
  static constexpr const char* kOnboardAddress = "10.77.0.1";
  static constexpr const char* kGroundAddress = "10.77.0.2";

  // Throws std::runtime_error (with the failing command's output) if the set-up fails.
  explicit TwoHosts(bool multicast = true);
  ~TwoHosts();
  TwoHosts(const TwoHosts&) = delete;
  TwoHosts& operator=(const TwoHosts&) = delete;

  const std::string& onboard() const { return onboard_; }
  const std::string& ground() const { return ground_; }
  // The veth end inside namespace `ns`.
  const std::string& veth(const std::string& ns) const { return ns == onboard_ ? veth_onboard_ : veth_ground_; }

  // Drops `percent` % of the packets entering and leaving the veth of `ns` (table inet flydar_loss).
  // UserData: only UDP packets to odd ports, which under the RTPS port mapping (7400 + 250 domain
  // + 11 + 2 participant) carry user traffic: DATA, HEARTBEAT, ACKNACK and GAP of every topic;
  // discovery (even ports) passes untouched.
  enum class Traffic { All, UserData };
  void add_loss(const std::string& ns, int percent, Traffic traffic = Traffic::All);
  // Packets dropped so far by the rules of table `table` in `ns` (sum of its counters).
  std::uint64_t dropped(const std::string& ns, const std::string& table) const;

  // Starts `exe args` inside namespace `ns` with extra environment.
  std::unique_ptr<ChildProcess> spawn(const std::string& ns, const std::string& exe,
                                      const std::vector<std::string>& args,
                                      const std::map<std::string, std::string>& env = {}) const;

  // Deletes namespaces named fl-on-*/fl-gr-* whose creating process no longer exists.
  static void remove_stale();

 private:
  void cleanup();
  void ip(const std::vector<std::string>& args) const;
  void nft(const std::string& ns, const std::string& ruleset) const;
  std::string onboard_, ground_, veth_onboard_, veth_ground_;
  std::string dir_;
};

}  // namespace flydar::testing
