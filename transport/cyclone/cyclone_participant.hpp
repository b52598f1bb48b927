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

namespace mitl::transport::cyclone {

class DomainLease;

class CycloneParticipant {
 public:
  /// Creates participant `name` on config.domain_id, creating the domain first unless this
  /// process already runs it. Configuration: config.cyclone_config, else $CYCLONEDDS_URI, else
  /// built_in_config(). QoS: liveliness lease config.lease (Cyclone's participant lease) and,
  /// with config.security_dir, the DDS Security plugins with the PKI of
  /// deploy/dds/security/make_pki.sh. Throws mitl::InvalidArgument for a bad config (lease,
  /// domain id, missing file, the domain already running with another configuration),
  /// TransportError when Cyclone refuses (its reason is on stderr).
  CycloneParticipant(const DdsConfig& config, const std::string& name);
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

 private:
  std::unique_ptr<DomainLease> domain_;
  dds_entity_t participant_ = 0;
  protocol::ParticipantId id_;
};

}  // namespace mitl::transport::cyclone
