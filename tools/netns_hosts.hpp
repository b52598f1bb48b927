#pragma once
/// \file netns_hosts.hpp
/// The hosts of `mitl launch --hosts FILE` made real on this machine (hosts_file.hpp has the
/// pure part): one network namespace per host with `lo` and `eth0` (one end of a veth pair, the
/// host's address, a route to the subnet only), and one more namespace, the switch, holding a
/// Linux bridge (multicast snooping off, so SPDP multicast reaches every port) with the other end
/// of every pair. The veth pairs are created directly inside those namespaces, so nothing ever
/// appears in the machine's own network namespace: its interfaces, routes and firewall are
/// neither touched nor in the path. Network faults are nftables tables inside a host's
/// namespace: `mitl_partition` (every packet in or out of eth0 dropped) and `mitl_netloss`
/// (`numgen random mod 10000 < P*10000 drop` in and out of eth0).
///
/// Names: the namespaces of the launcher with pid P are `mitlh<P>-<host>` and `mitlh<P>sw`;
/// the links inside them are eth0 (hosts) and br0, p0, p1, ... (the switch). Deleting the
/// namespaces deletes the links with them. Needs root (CAP_SYS_ADMIN, CAP_NET_ADMIN) and `ip`
/// (iproute2); faults need `nft` (nftables).
#include <sys/types.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mitl/experiment/hosts_file.hpp"

namespace mitl::cli {

/// Why runs on hosts cannot be made here ("" when they can): not root, or no `ip`. With
/// `faults`, also no `nft`.
[[nodiscard]] std::string netns_unavailable(bool faults);

/// The namespace names a launcher with pid `pid` gives its hosts and its switch.
[[nodiscard]] std::string netns_name(pid_t pid, const std::string& host);
[[nodiscard]] std::string switch_netns_name(pid_t pid);
/// The pid of the launcher that made namespace `name` (by the names above); 0 when it is not one.
[[nodiscard]] pid_t netns_owner(const std::string& name);
/// The names of `ip netns list`.
[[nodiscard]] std::vector<std::string> list_netns();
/// Deletes the namespaces of launchers that no longer run (killed by SIGKILL before they could
/// clean up). Namespaces of running launchers and all others are left alone.
void remove_stale_netns();

/// The network of one run. The constructor builds it (and undoes what it built when a step
/// fails, then throws Exit: 2 when permission is denied, 70 otherwise); the destructor deletes
/// it. Call destroy() once no process runs in the namespaces any more.
/// A launcher killed with SIGKILL cannot delete them: before it makes any, the constructor
/// starts a reaper, a shell in a session of its own (so a kill of the launcher's process group
/// spares it) that blocks on a pipe only the launcher holds and, when that pipe closes (the
/// launcher's destroy() or its death, whatever the cause), deletes the run's namespaces by name;
/// after destroy() they are gone already and it finds nothing. destroy() waits for it.
class NetnsHosts {
 public:
  explicit NetnsHosts(const HostsFile& hosts);
  NetnsHosts(const NetnsHosts&) = delete;
  NetnsHosts& operator=(const NetnsHosts&) = delete;
  ~NetnsHosts();

  /// The namespace of `host`.
  [[nodiscard]] std::string netns(const std::string& host) const;
  /// argv that runs `argv` inside the namespace of `host` (`ip netns exec NS ...`: it setns()es
  /// and execs, so the process keeps the pid it was started with).
  [[nodiscard]] std::vector<std::string> inside(const std::string& host, const std::vector<std::string>& argv) const;

  /// Drops packets in and out of `host`'s eth0 with probability p (0..1) from now on.
  void set_loss(const std::string& host, double p);
  /// Cuts `host` off from every other host / reconnects it. Nested calls count: the host is
  /// reconnected when every partition() has had its heal().
  void partition(const std::string& host);
  /// Returns the packets the partition dropped (0 while an outer one still holds, -1 unknown).
  long heal(const std::string& host);
  /// Packets dropped so far by nftables table `table` ("mitl_netloss", "mitl_partition") in
  /// `host`'s namespace; -1 when the table is not there.
  [[nodiscard]] long dropped(const std::string& host, const std::string& table) const;
  /// Packets `host`'s eth0 has received and sent ({-1, -1} when unknown).
  [[nodiscard]] std::pair<long, long> eth0_packets(const std::string& host) const;

  /// Deletes the namespaces (and with them the bridge and the veth pairs). Idempotent.
  void destroy();

 private:
  const HostsFile& hosts_;
  pid_t pid_;
  std::vector<std::string> made_;     ///< namespaces created, to delete
  std::map<std::string, int> cut_;    ///< partition depth per host
  int reaper_fd_ = -1;                ///< the write end of the reaper's pipe (see class comment)
  pid_t reaper_ = -1;

  /// Starts the reaper for `names` (hosts first, the switch last, as destroy() deletes them).
  void start_reaper(const std::vector<std::string>& names);
};

}  // namespace mitl::cli
