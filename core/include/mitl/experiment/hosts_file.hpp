#pragma once
/// \file hosts_file.hpp
/// A hosts file (`mitl launch --hosts FILE`, the campaign key `hosts`; docs/experiment.md):
/// which process of a run (the world, each robot) runs on which host, and how the hosts are
/// realised. The one realisation is `network: netns`: every host is a network namespace of this
/// machine with one address on a subnet, joined to the others through a Linux bridge, made by
/// `mitl launch` for the run and deleted afterwards (tools/netns_hosts.hpp). This header is the
/// pure part: the model, the parser (through the scenario loader's YAML reader, so a bad file is
/// a Diagnostic naming file, line, column and key) and the check against a scenario's roster.
///
/// ```yaml
/// network: netns
/// subnet: 10.77.0.0/24
/// fastdds_profile: ../dds/udp_only.xml      # relative to this file
/// cyclone_config: ../dds/cyclone_hosts.xml
/// hosts:
///   a: {address: 10.77.0.1, processes: [world]}
///   b: {address: 10.77.0.2, processes: [R0, R1]}
///   c: {processes: [R2, R3, R4]}            # default address: the subnet's (index + 1)-th
/// ```
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/base/diagnostic.hpp"
#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// The name of the world's process in a hosts file.
inline constexpr std::string_view kWorldProcess = "world";
/// At most this many hosts (each needs a namespace, a veth pair and an address).
inline constexpr std::size_t kMaxHosts = 64;

/// A host name: 1 to 16 letters, digits, '_' or '-', starting with a letter (it becomes part of
/// a namespace name and of fault specs such as `partition:c@10:4`).
[[nodiscard]] bool is_host_name(std::string_view s);

/// One host.
struct HostSpec {
  std::string name;
  std::uint32_t address = 0;            ///< IPv4, host byte order
  std::vector<std::string> processes;   ///< "world" and robot names, in file order
  int line = 0;                         ///< where its key is written (1-based)
  std::vector<int> process_lines;       ///< per process, where it is written
  std::vector<int> process_columns;
};

/// A parsed hosts file.
struct HostsFile {
  std::string file;             ///< as given to the parser
  std::string network = "netns";
  std::uint32_t subnet = 0;     ///< network address, host byte order
  int prefix = 24;              ///< prefix length, 8..30
  /// Fast DDS profile / Cyclone configuration for every process of the run (UDP only: there is
  /// no shared memory between hosts). As written; load_hosts_file() resolves them against the
  /// file's directory. Empty when absent (then `mitl launch` needs --profile / --cyclone-config).
  std::string fastdds_profile, cyclone_config;
  std::vector<HostSpec> hosts;  ///< file order

  /// The host named `name`; nullptr when there is none.
  [[nodiscard]] const HostSpec* host(std::string_view name) const;
  /// The host running `process` ("world" or a robot); nullptr when none does.
  [[nodiscard]] const HostSpec* host_of(std::string_view process) const;
};

/// "10.77.0.1".
[[nodiscard]] std::string format_ipv4(std::uint32_t address);

/// Reads a hosts file from YAML text; `file` names it in diagnostics. Keys: network (netns, the
/// default), subnet (required, A.B.C.D/N with N in 8..30 and no host bits set), fastdds_profile,
/// cyclone_config, hosts (required: a mapping from host name to {address, processes}). Checks:
/// known keys, types, host names, addresses on the subnet (not its network or broadcast
/// address) and distinct, every host running at least one process, no process placed twice.
/// With `roster`, also: every robot of the scenario placed on a host, the world placed, and no
/// name that is neither "world" nor one of its robots.
Result<HostsFile> parse_hosts_file(std::string_view yaml_text, std::string_view file = "",
                                   const Scenario* roster = nullptr);

/// Reads the file and parses it (with the roster check when `roster` is given), then resolves
/// fastdds_profile and cyclone_config against the file's directory. A missing or unreadable
/// file is a Diagnostic too.
Result<HostsFile> load_hosts_file(const std::string& path, const Scenario* roster = nullptr);

}  // namespace mitl
