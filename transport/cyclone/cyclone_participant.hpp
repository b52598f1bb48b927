#pragma once
/// \file cyclone_participant.hpp
/// One Cyclone DDS participant of the run: its domain (configuration), lease, security and
/// GUID. Cyclone configures the network per domain, not per participant, and refuses a second
/// dds_create_domain() for a domain id this process already runs: participants of one process
/// on one domain (a test that runs the world and agents in-process) share the domain and must
/// ask for the same configuration.
#include <dds/dds.h>

#include <memory>
#include <string>

#include "mitl/protocol/participant_id.hpp"
#include "mitl/transport/dds_config.hpp"
#include "mitl/transport/discovery.hpp"

namespace mitl::transport::cyclone {

class DomainLease;

class CycloneParticipant {
 public:
  /// Creates participant `name` on config.domain_id, creating the domain first unless this
  /// process already runs it. Configuration: config.cyclone_config, else $CYCLONEDDS_URI, else
  /// built_in_config(); under Discovery::Peers followed by peers_config(config, role), which
  /// overrides the file's multicast, participant index and peers. QoS: liveliness lease
  /// config.lease (Cyclone's participant lease) and, with config.security_dir, the DDS Security
  /// plugins with the PKI of deploy/dds/security/make_pki.sh. Throws mitl::InvalidArgument for
  /// a bad config (lease, domain id, missing file, discovery Server or a bad peers address, the
  /// domain already running with another configuration), TransportError when Cyclone refuses
  /// (its reason is on stderr; a Hub whose participant index 0 is taken, say).
  CycloneParticipant(const DdsConfig& config, const std::string& name, DiscoveryRole role = DiscoveryRole::Member);
  /// close().
  ~CycloneParticipant();
  CycloneParticipant(const CycloneParticipant&) = delete;
  CycloneParticipant& operator=(const CycloneParticipant&) = delete;

  /// The participant entity; 0 after close().
  [[nodiscard]] dds_entity_t entity() const { return participant_; }
  /// Its GUID prefix, the bytes every other vendor sees in discovery (RTPS byte order).
  [[nodiscard]] const protocol::ParticipantId& id() const { return id_; }
  /// Topic `name` of type `type` on this participant. Throws TransportError when refused.
  [[nodiscard]] dds_entity_t topic(const std::string& name, const dds_topic_descriptor_t& type) const;
  /// Deletes the participant with everything it contains (waiting for listener callbacks in
  /// progress), then lets go of the domain. Idempotent.
  void close();

  /// The configuration used when neither DdsConfig::cyclone_config nor $CYCLONEDDS_URI is
  /// set: default interfaces and transports, SPDP every 100 ms, no shared memory.
  [[nodiscard]] static std::string built_in_config();
  /// The fragment applied after every other configuration: the protocol's largest sample as
  /// Cyclone's MaxSampleSize (wire_limits.hpp), so that an oversize sample from anyone on the
  /// domain is dropped before it is reassembled.
  [[nodiscard]] static std::string limits_config();
  /// The configuration fragment of Discovery::Peers (discovery.hpp) for `role`, applied after the
  /// base configuration: no multicast; Hub: participant index 0; Member: ephemeral ports and
  /// the one peer config.discovery_address at the hub's port. Throws InvalidArgument for a bad
  /// address.
  [[nodiscard]] static std::string peers_config(const DdsConfig& config, DiscoveryRole role);

 private:
  std::unique_ptr<DomainLease> domain_;
  dds_entity_t participant_ = 0;
  protocol::ParticipantId id_;
};

}  // namespace mitl::transport::cyclone
