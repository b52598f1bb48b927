#pragma once
/// \file participant_factory.hpp
/// Creates DomainParticipants and the QoS of our endpoints, from an XML profile file when one is
/// given and from built-in settings otherwise. Only transport/ sources include this header.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "mitl/protocol/log.hpp"
#include "mitl/protocol/participant_id.hpp"
#include "mitl/transport/dds_config.hpp"
#include "mitl/transport/discovery.hpp"
#include "mitl/transport/transport_error.hpp"

namespace mitl::transport {

using protocol::log_limited;
using protocol::log_line;

/// Deletes every entity the participant contains, then the participant itself, so that its
/// shared-memory segments and ports are released on a clean exit.
struct ParticipantDeleter {
  void operator()(eprosima::fastdds::dds::DomainParticipant* participant) const;
};
using ParticipantPtr = std::unique_ptr<eprosima::fastdds::dds::DomainParticipant, ParticipantDeleter>;

/// What an endpoint's topic needs from the middleware.
enum class TopicKind {
  /// Observations, decisions, control, ping: RELIABLE, VOLATILE (a re-matched reader must not
  /// get old rounds replayed), KEEP_LAST 32 per instance. Lockstep keeps at most two samples
  /// in flight per topic, so 32 never drops a round; unlike KEEP_ALL, a full history never
  /// blocks the world on a dead reader.
  Stream,
  /// Agent status: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: a late-joining world sees each
  /// agent's latest state.
  Latched,
};

/// Loads a Fast DDS XML profile file into the process-wide participant factory. Returns false
/// (and logs) when Fast DDS does not answer RETCODE_OK; one bad element fails the whole file.
[[nodiscard]] bool load_profile_file(const std::string& path);

/// See file comment. Cheap to copy.
class ParticipantFactory {
 public:
  /// Resolves the profile (config.profile_file, else $MITL_DDS_PROFILE, else none) and loads it.
  /// Throws mitl::InvalidArgument when a named profile file does not load, when
  /// lease/announcement are not positive with announcement < lease, when a security
  /// directory is given without an identity or lacks one of its files, or when
  /// config.discovery is Peers (Cyclone's) or its address does not parse.
  explicit ParticipantFactory(DdsConfig config);

  /// The XML file in use; empty when the built-in QoS is used.
  [[nodiscard]] const std::string& profile_file() const { return profile_file_; }
  [[nodiscard]] const DdsConfig& config() const { return config_; }

  /// A participant named `name` on config().domain_id. Built-in QoS: default transports
  /// (SHM + UDPv4), participant lease = config().lease, announcements every
  /// config().announcement. With a profile: the <participant> marked is_default_profile in it
  /// (none marked: Fast DDS defaults). Under Discovery::Server, on top of either: `role` Hub
  /// makes it the Discovery Server listening on config().discovery_address, Member a client of
  /// that server (see discovery.hpp); the profile's own discovery protocol and servers are
  /// replaced. `prefix`: the GUID prefix to take instead of Fast DDS's own (a plain QoS field,
  /// which is why proofs must be fresh per run; mitl-rogue's replay uses it). Throws
  /// TransportError when Fast DDS refuses (a Hub whose port is taken, say).
  [[nodiscard]] ParticipantPtr create(const std::string& name, DiscoveryRole role = DiscoveryRole::Member,
                                      const std::optional<protocol::ParticipantId>& prefix = std::nullopt) const;

  /// Writer QoS for `kind`, starting from the publisher's defaults (the XML default data_writer
  /// profile, if any). Always: data sharing off and DYNAMIC_RESERVE history memory, because
  /// sample sizes range from 20 B to megabytes and preallocating the maximum would cost
  /// gigabytes. Liveliness AUTOMATIC with config().lease unless the profile set a finite one.
  [[nodiscard]] eprosima::fastdds::dds::DataWriterQos writer_qos(const eprosima::fastdds::dds::Publisher& publisher,
                                                                 TopicKind kind) const;
  /// Reader QoS matching writer_qos() for `kind`. Built-in QoS: no requested liveliness lease
  /// (each sample would re-arm a timer); peers are declared lost by the participant lease.
  [[nodiscard]] eprosima::fastdds::dds::DataReaderQos reader_qos(const eprosima::fastdds::dds::Subscriber& subscriber,
                                                                 TopicKind kind) const;

 private:
  void check_security_files() const;
  void enable_security(eprosima::fastdds::dds::DomainParticipantQos& qos) const;
  void enable_discovery_server(eprosima::fastdds::dds::DomainParticipantQos& qos, DiscoveryRole role) const;

  DdsConfig config_;
  DiscoveryAddress discovery_address_;  ///< config_.discovery_address parsed (Server only)
  std::string profile_file_;
  std::string participant_profile_;  ///< the file's default <participant> profile, may be empty
};

}  // namespace mitl::transport
