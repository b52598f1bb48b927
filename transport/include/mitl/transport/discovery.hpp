#pragma once
/// \file discovery.hpp
/// How the participants of a run find each other (docs/dds.md, "Discovery for many processes",
/// deploy/dds/README.md). No DDS header here: world/ and agents/ parse and check the choice
/// before the transport starts.
#include <optional>
#include <string>
#include <string_view>

#include "mitl/transport/vendor.hpp"

namespace mitl::transport {

/// Participant discovery of a run. Every process of one run must use the same mode.
enum class Discovery {
  /// RTPS simple discovery: every participant announces itself by multicast to all others
  /// (SPDP) and then exchanges its endpoints with each of them (SEDP). Nothing to configure,
  /// but every participant learns about every other one, agents about agents too, although
  /// in the relay pattern agents share no topic: the work grows with the square of the number
  /// of processes. Both vendors.
  Simple,
  /// Fast DDS Discovery Server: the world's participant is the server, listening for
  /// discovery on the UDPv4 address `DdsConfig::discovery_address` (HOST:PORT), and every
  /// agent is a client that announces itself only there. The server passes on to a client only
  /// the participants whose endpoints match its own, which in the relay pattern is the world
  /// alone: work linear in the number of processes, no multicast. Fast DDS only.
  Server,
  /// Cyclone DDS static peers, no multicast at all: the world's participant takes participant
  /// index 0 of the domain, so that its discovery port is known (7400 + 250 domain + 10), and
  /// every agent announces itself by unicast to that port on `DdsConfig::discovery_address`
  /// (the world's host) from ports of its own choosing; the world answers every agent it
  /// hears and keeps announcing itself to them. Agents never hear of each other. Cyclone only.
  Peers,
};

/// Which side of the run's discovery a participant is on. The world is the hub: it is
/// the Fast DDS server, the Cyclone peer at a known port. Meaningless under Simple.
enum class DiscoveryRole {
  Hub,     ///< the world
  Member,  ///< an agent (or any other participant of the run)
};

/// "simple", "server" or "peers".
[[nodiscard]] std::string to_string(Discovery d);

/// The mode `name` spells ("simple", "server", "peers"); nullopt for anything else.
[[nodiscard]] std::optional<Discovery> parse_discovery(std::string_view name);

/// Where the hub of `d` is when DdsConfig::discovery_address is empty: 127.0.0.1:11811 for
/// Server (the port `fastdds discovery` uses by default), 127.0.0.1 for Peers, "" for Simple.
[[nodiscard]] std::string default_discovery_address(Discovery d);

/// A discovery address taken apart.
struct DiscoveryAddress {
  std::string host;  ///< IPv4 in dotted form (Server); IPv4 or host name (Peers)
  int port = 0;      ///< 1..65535 for Server; 0 for Peers (the port follows from the domain)
};

/// `address` (empty: default_discovery_address(d)) checked for mode `d`: Server wants
/// "A.B.C.D:PORT" (Fast DDS locators are addresses, not names), Peers a host alone ("A.B.C.D"
/// or a name of letters, digits, '-' and '.'; the port is the world's, fixed by the domain).
/// Returns the parts, or nullopt with `error` saying what is wrong. Simple takes no address:
/// a non-empty one is an error (it would be ignored).
[[nodiscard]] std::optional<DiscoveryAddress> parse_discovery_address(Discovery d, const std::string& address,
                                                                      std::string& error);

/// Why `vendor` cannot run discovery `d` with `address` (with DDS Security when `secure`), or ""
/// when it can: Server is Fast DDS only and without security (with the run's PKI no agent ever
/// joined a world serving discovery; Fast DDS derives a secure participant's GUID prefix from its
/// certificate, which may be why: clients look for the server by a fixed prefix), Peers Cyclone
/// only (with security too), and the address must parse (parse_discovery_address). For the
/// command lines, which report it as bad input before any DDS entity exists.
[[nodiscard]] std::string discovery_error(Vendor vendor, Discovery d, const std::string& address, bool secure);

/// The UDP port of the world's participant under Peers: participant index 0 in the default
/// RTPS port mapping, 7400 + 250 domain + 10.
[[nodiscard]] constexpr int peers_hub_port(int domain) { return 7400 + 250 * domain + 10; }

}  // namespace mitl::transport
