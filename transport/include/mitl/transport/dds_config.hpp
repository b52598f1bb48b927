#pragma once
/// \file dds_config.hpp
/// DDS settings shared by the world and the agents. No DDS header here, so world/ and agents/
/// can configure the transport without including Fast DDS.
#include <chrono>
#include <string>

#include "mitl/transport/discovery.hpp"

namespace mitl::transport {

/// Environment variable naming an XML profile file, used when DdsConfig::profile_file is empty.
inline constexpr const char* kProfileEnvVar = "MITL_DDS_PROFILE";

struct DdsConfig {
  /// DDS domain; every process of one run must use the same one. 0..232 with the default UDP
  /// port mapping.
  int domain_id = 0;
  /// Fast DDS XML profile file (see deploy/dds/). Empty: $MITL_DDS_PROFILE; empty too: the
  /// built-in QoS (SHM + UDP, participant lease and writer lease `lease`).
  std::string profile_file;
  /// Participant lease and writer liveliness lease (AUTOMATIC): how long after a kill -9 or a
  /// SIGSTOP the peer is declared lost (its participant expires and its endpoints unmatch).
  /// Ignored for writers whose XML default profile sets a finite lease itself.
  std::chrono::milliseconds lease{2000};
  /// How often liveliness is asserted; must be well below `lease`.
  std::chrono::milliseconds announcement{500};
  /// DDS Security (deploy/dds/security/make_pki.sh): a directory with ca.pem, governance.p7s
  /// and, for `security_identity`, <identity>.cert.pem, <identity>.key.pem and
  /// <identity>.permissions.p7s. Empty: no security (anyone on the domain can join).
  std::string security_dir;
  /// Whose certificate and permissions: "world" or the robot's name.
  std::string security_identity;
  /// Cyclone DDS XML configuration file (deploy/dds/cyclone.xml, cyclone_hosts.xml); used only by
  /// the Cyclone transport, as profile_file is only by Fast DDS. Empty: $CYCLONEDDS_URI if set;
  /// empty too: a built-in configuration (default interfaces, participant announced every
  /// 100 ms). Whatever the file says, participant lease and writer lease are `lease` (set as
  /// QoS, which overrides Discovery/LeaseDuration) and security comes from `security_dir`.
  std::string cyclone_config;
  /// How the participants of the run find each other (discovery.hpp); every process of a run
  /// must use the same. Under Server and Peers the world is the hub (DiscoveryRole): the world
  /// adapters create their participant as Hub, the agent adapters as Member. Applied on top of
  /// the profile or configuration file, whose own discovery settings it replaces.
  Discovery discovery = Discovery::Simple;
  /// Server: the world's discovery server, "A.B.C.D:PORT" (it listens there; agents announce
  /// themselves there). Peers: the world's host. Empty: default_discovery_address(discovery).
  /// Simple: must be empty.
  std::string discovery_address{};
};

}  // namespace mitl::transport
