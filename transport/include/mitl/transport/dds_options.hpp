#pragma once
/// \file dds_options.hpp
/// The DDS command-line options every process of a run takes alike (mitl-world, mitl-heavy,
/// mitl-agile): vendor, domain, Fast DDS profile, Cyclone configuration, DDS Security and
/// discovery. One definition, so the processes cannot drift apart in spelling or checks. CLI11
/// only, no DDS header.
#include <CLI/CLI.hpp>
#include <string>

#include "mitl/transport/dds_config.hpp"
#include "mitl/transport/discovery.hpp"
#include "mitl/transport/vendor.hpp"

namespace mitl::transport {

/// The options as given (validated by CLI11 where a check is local to one option).
struct DdsOptions {
  std::string transport = "fastdds";
  int domain = 0;
  std::string profile;
  std::string cyclone_config;
  std::string security;
  std::string discovery = "simple";
  std::string discovery_address;

  /// Registers the options on `app`; `profile_help` describes --profile's default.
  void add_to(CLI::App& app, const std::string& profile_help) {
    app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
    app.add_option("--transport", transport, "DDS implementation: fastdds or cyclone")
        ->check(CLI::IsMember({"fastdds", "cyclone"}));
    app.add_option("--profile", profile, profile_help);
    app.add_option("--cyclone-config", cyclone_config, "Cyclone DDS XML configuration (default: $CYCLONEDDS_URI or built-in)")
        ->check(CLI::ExistingFile);
    app.add_option("--security", security, "DDS Security: directory made by deploy/dds/security/make_pki.sh (default: none)")
        ->check(CLI::ExistingDirectory);
    app.add_option("--discovery", discovery,
                   "How participants find each other: simple (multicast), server (Fast DDS Discovery Server: the world "
                   "serves, agents are clients) or peers (Cyclone static peers: agents announce themselves to the "
                   "world's host); the same for every process of a run")
        ->check(CLI::IsMember({"simple", "server", "peers"}));
    app.add_option("--discovery-address", discovery_address,
                   "server: the world's discovery server A.B.C.D:PORT (default 127.0.0.1:11811); peers: the world's "
                   "host (default 127.0.0.1)");
  }

  [[nodiscard]] Vendor vendor() const { return *parse_vendor(transport); }

  /// What is wrong with the combination (e.g. server discovery over Cyclone), "" when nothing.
  /// Call after parsing.
  [[nodiscard]] std::string error() const {
    return discovery_error(vendor(), *parse_discovery(discovery), discovery_address, !security.empty());
  }

  /// `dds` with these options filled in; the security identity is the caller's.
  void apply_to(DdsConfig& dds) const {
    dds.domain_id = domain;
    dds.profile_file = profile;
    dds.cyclone_config = cyclone_config;
    dds.discovery = *parse_discovery(discovery);
    dds.discovery_address = discovery_address;
    dds.security_dir = security;
  }
};

}  // namespace mitl::transport
