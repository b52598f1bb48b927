#include "participant_factory.hpp"

#include "fastdds_log.hpp"

#include <cstdlib>
#include <filesystem>
#include <malloc.h>
#include <mutex>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/types/TypesBase.h>
#include <string_view>
#include <tinyxml2.h>

#include "dds_util.hpp"
#include "mitl/base/error.hpp"
#include "mitl/protocol/log.hpp"

namespace mitl::transport {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr std::int32_t kStreamDepth = 32;
constexpr std::uint32_t kHeartbeatPeriodNs = 100'000'000;
constexpr std::uint32_t kSyncPeriodNs = 100'000'000;

template <class Qos>
void apply_common(Qos& q, TopicKind kind) {
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  if (kind == TopicKind::Stream) {
    q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = kStreamDepth;
    q.resource_limits().max_samples_per_instance = kStreamDepth;
  } else {
    q.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
  }
  q.resource_limits().max_instances = 1;  // the topics are unkeyed (idl/mitl.idl)
  // Small initial pools: the defaults preallocate 100 samples per endpoint.
  q.resource_limits().allocated_samples = 4;
  q.resource_limits().extra_samples = 1;
  // Writers: buffers are freed after each sample, not pooled at their largest size (readers are
  // preallocated and bounded instead, reader_qos()): anyone may write 10 MB
  // samples on our topics (rejected, but received), and a pool of 32 such buffers per reader
  // took the world to 0.5-1 GB within seconds.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  q.data_sharing().off();
}

/// The profile_name of the <participant> element marked is_default_profile="true" in `path`,
/// empty when there is none (or the file does not parse; Fast DDS reports that itself).
std::string default_participant_profile(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) return {};
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root) return {};
  // Both layouts Fast DDS accepts: <dds><profiles>...</profiles></dds> and a bare <profiles>.
  const tinyxml2::XMLElement* profiles =
      std::string_view(root->Name()) == "profiles" ? root : root->FirstChildElement("profiles");
  for (const tinyxml2::XMLElement* e = profiles ? profiles->FirstChildElement("participant") : nullptr; e;
       e = e->NextSiblingElement("participant")) {
    if (e->BoolAttribute("is_default_profile", false)) {
      const char* name = e->Attribute("profile_name");
      return name ? name : "";
    }
  }
  return {};
}

}  // namespace

void ParticipantDeleter::operator()(dds::DomainParticipant* participant) const {
  if (!participant) return;
  if (participant->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
    log_line("could not delete the entities of a participant");
  }
  if (dds::DomainParticipantFactory::get_instance()->delete_participant(participant) != ReturnCode_t::RETCODE_OK) {
    log_line("could not delete a participant; its /dev/shm segments may remain (fastdds shm clean)");
  }
}

bool load_profile_file(const std::string& path) {
  const ReturnCode_t rc = dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path);
  if (rc != ReturnCode_t::RETCODE_OK) {
    log_line("DDS profile file '" + path +
             "' did not load (missing, unreadable, or invalid: one bad element fails the whole file)");
    return false;
  }
  return true;
}

namespace {

/// Large samples (anyone may send 10 MB formulas; they are rejected, but received first) must go
/// back to the system when freed. glibc raises its mmap threshold to the size of every mmapped
/// block that is freed, so after the first 10 MB sample the next ones came from the heap arenas
/// of the receiving threads and stayed there: the world grew to 0.4-1 GB under such a flood.
/// A fixed threshold turns that adjustment off. Process wide, once.
void keep_large_blocks_mmapped() {
  static std::once_flag once;
  std::call_once(once, [] { (void)::mallopt(M_MMAP_THRESHOLD, 256 * 1024); });
}

}  // namespace

ParticipantFactory::ParticipantFactory(DdsConfig config) : config_(std::move(config)) {
  keep_large_blocks_mmapped();
  detail::route_fastdds_log();
  if (config_.lease.count() <= 0 || config_.announcement.count() <= 0 || config_.announcement >= config_.lease) {
    throw InvalidArgument("DDS liveliness: need 0 < announcement < lease");
  }
  if (config_.domain_id < 0 || config_.domain_id > 232) {
    throw InvalidArgument("DDS domain id " + std::to_string(config_.domain_id) + " outside 0..232");
  }
  if (!config_.security_dir.empty()) check_security_files();
  if (const std::string e = discovery_error(Vendor::FastDds, config_.discovery, config_.discovery_address,
                                            !config_.security_dir.empty());
      !e.empty()) {
    throw InvalidArgument("Fast DDS: " + e);
  }
  std::string error;
  discovery_address_ = *parse_discovery_address(config_.discovery, config_.discovery_address, error);
  profile_file_ = config_.profile_file;
  if (profile_file_.empty()) {
    if (const char* env = std::getenv(kProfileEnvVar); env && *env) profile_file_ = env;
  }
  if (!profile_file_.empty()) {
    if (!load_profile_file(profile_file_)) {
      throw InvalidArgument("DDS profile file '" + profile_file_ + "' does not load");
    }
    participant_profile_ = default_participant_profile(profile_file_);
  }
}

ParticipantPtr ParticipantFactory::create(const std::string& name, DiscoveryRole role,
                                          const std::optional<protocol::ParticipantId>& prefix) const {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // get_default_participant_qos(), not PARTICIPANT_QOS_DEFAULT: only the former carries an XML
  // default profile loaded at start-up ($FASTRTPS_DEFAULT_PROFILES_FILE). But Fast DDS 2.9.1
  // does not refresh it after load_XML_profiles_file (checked: the lease stays at 20 s, even
  // after set_default_participant_qos(PARTICIPANT_QOS_DEFAULT)), so a file we load is applied
  // by the name of its default participant profile.
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (!participant_profile_.empty() &&
      factory->get_participant_qos_from_profile(participant_profile_, qos) != ReturnCode_t::RETCODE_OK) {
    throw TransportError("DDS participant profile '" + participant_profile_ + "' of '" + profile_file_ +
                         "' cannot be applied");
  }
  qos.name(name);
  if (!config_.security_dir.empty()) enable_security(qos);
  if (config_.discovery == Discovery::Server) enable_discovery_server(qos, role);
  if (profile_file_.empty()) {
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.leaseDuration = detail::to_dds(config_.lease);
    discovery.leaseDuration_announcementperiod = detail::to_dds(config_.announcement);
    // UDPv4 only, no shared memory, also on one host. Fast DDS's SHM port is guarded by an
    // interprocess mutex in /dev/shm: a robot SIGSTOPped while one of its threads holds its own
    // port's mutex makes every push into that port wait 1 s for it (Fast DDS's interprocess lock
    // timeout), and all of a participant's sends share one lock (RTPSParticipantImpl::sendSync),
    // so the world's event thread, stuck in a heartbeat to the stopped robot, held back the
    // world's traffic to every robot: all missed the 2 s deadline. A socket has no such lock: a
    // stopped reader's datagrams are dropped and repaired by the reliable protocol.
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  if (prefix) std::copy(prefix->bytes.begin(), prefix->bytes.end(), qos.wire_protocol().prefix.value);
  dds::DomainParticipant* p = factory->create_participant(static_cast<dds::DomainId_t>(config_.domain_id), qos);
  if (!p) {
    throw TransportError("cannot create DDS participant '" + name + "' on domain " + std::to_string(config_.domain_id) +
                         (config_.discovery == Discovery::Server && role == DiscoveryRole::Hub
                              ? " as the discovery server on " + discovery_address_.host + ":" +
                                    std::to_string(discovery_address_.port) + " (is the port taken?)"
                              : ""));
  }
  return ParticipantPtr(p);
}

void ParticipantFactory::check_security_files() const {
  // Fast DDS only says that the participant could not be created; name the missing file here.
  if (config_.security_identity.empty()) throw InvalidArgument("DDS security: no identity given");
  const std::string& id = config_.security_identity;
  for (const std::string& leaf : {std::string("ca.pem"), std::string("governance.p7s"), id + ".cert.pem",
                                 id + ".key.pem", id + ".permissions.p7s"}) {
    const auto path = std::filesystem::path(config_.security_dir) / leaf;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      throw InvalidArgument("DDS security: " + path.string() + " is missing (deploy/dds/security/make_pki.sh makes it)");
    }
  }
}

void ParticipantFactory::enable_security(dds::DomainParticipantQos& qos) const {
  // The DDS Security 1.1 built-in plugins of Fast DDS, configured as participant properties.
  const auto file = [&](const std::string& leaf) {
    // PKIDH and Permissions take "file://" + a path (relative to the working directory, or
    // absolute: "file:///...").
    return "file://" + std::filesystem::absolute(std::filesystem::path(config_.security_dir) / leaf).string();
  };
  const std::string& id = config_.security_identity;
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("ca.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(id + ".cert.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(id + ".key.pem"));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("ca.pem"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file("governance.p7s"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(id + ".permissions.p7s"));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

void ParticipantFactory::enable_discovery_server(dds::DomainParticipantQos& qos, DiscoveryRole role) const {
  namespace rtps = eprosima::fastrtps::rtps;
  rtps::Locator_t locator;  // UDPv4
  rtps::IPLocator::setIPv4(locator, discovery_address_.host);
  rtps::IPLocator::setPhysicalPort(locator, static_cast<std::uint16_t>(discovery_address_.port));
  // Fast DDS 2.9 clients must know their server's GUID prefix. The one of server id 0 is what
  // `fastdds discovery -i 0` and ROS_DISCOVERY_SERVER use, so a stand-alone server started that
  // way can serve our agents as well as the world can (deploy/dds/README.md). It is the same in
  // every run: a GUID prefix needs to be unique only within a domain, and the world proves itself
  // by an HMAC over it keyed with the run's secret (mitl/protocol/run_proof.hpp), not by the
  // prefix itself.
  rtps::GuidPrefix_t server_prefix;
  if (!rtps::get_server_client_default_guidPrefix(0, server_prefix)) {
    throw TransportError("Fast DDS: no default discovery server GUID prefix");
  }
  auto& builtin = qos.wire_protocol().builtin;
  auto& discovery = builtin.discovery_config;
  if (role == DiscoveryRole::Hub) {
    discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::SERVER;
    qos.wire_protocol().prefix = server_prefix;
    // Discovery traffic only here; user data keeps the default locators (shared memory and
    // UDP on one host).
    builtin.metatrafficUnicastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(locator);
    discovery.m_DiscoveryServers.clear();  // a server of its own, connected to no other
  } else {
    discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
    rtps::RemoteServerAttributes server;
    server.guidPrefix = server_prefix;
    server.metatrafficUnicastLocatorList.push_back(locator);
    discovery.m_DiscoveryServers.clear();
    discovery.m_DiscoveryServers.push_back(server);
  }
  // How often a client that has not heard from its server yet announces itself again, and the
  // server's own period: 450 ms by default. Agents start together with the world, so an agent's
  // first announcement may come before the server listens, and the default would add up to
  // 450 ms to that agent's discovery; 100 ms is Cyclone's SPDP interval here (cyclone.xml).
  discovery.discoveryServer_client_syncperiod = Duration_t(0, kSyncPeriodNs);
}

dds::DataWriterQos ParticipantFactory::writer_qos(const dds::Publisher& publisher, TopicKind kind) const {
  dds::DataWriterQos q = publisher.get_default_datawriter_qos();
  apply_common(q, kind);
  // A reliable write blocks at most this long when the history is full (a stalled reader).
  q.reliability().max_blocking_time = Duration_t(0, 100'000'000);
  // A sample written while the peer's reader is still half-matched (it knows of no writer yet and
  // drops the data) is repaired only at the next periodic heartbeat: 3 s by default, which made
  // the first Ready status of an agent arrive 3 s late in about every second run.
  q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, kHeartbeatPeriodNs);
  if (profile_file_.empty() || q.liveliness().lease_duration == eprosima::fastrtps::c_TimeInfinite) {
    q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = detail::to_dds(config_.lease);
    q.liveliness().announcement_period = detail::to_dds(config_.announcement);
  }
  return q;
}

dds::DataReaderQos ParticipantFactory::reader_qos(const dds::Subscriber& subscriber, TopicKind kind) const {
  dds::DataReaderQos q = subscriber.get_default_datareader_qos();
  apply_common(q, kind);
  // KEEP_ALL within the resource limits at every reader: a flood that fills the history is
  // refused unacknowledged (the writer repairs it) instead of pushing a robot's own sample out,
  // as KEEP_LAST would.
  q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  q.history().depth = kStreamDepth;
  q.resource_limits().max_samples_per_instance = kStreamDepth;
  q.resource_limits().max_samples = kStreamDepth;
  // Samples in a pool of fixed-size buffers, the size being the protocol's bound for the type
  // (GuardedType in dds_util.hpp): Fast DDS then refuses an oversize sample, or the first
  // fragment of one, before it reserves anything (ReaderHistory::can_change_be_added_nts), and
  // no writer can make a reader hold more than max_samples of them. One buffer up front.
  // Not DYNAMIC_RESERVE (this project's choice until issue 20): a reader in that mode crashed
  // under a flood of fragmented 64 KiB samples from a second writer (a freed CacheChange_t
  // still referenced by the reader's instance, dereferenced in ReadTakeCommand's dynamic_cast
  // of its payload owner; 3 of 4 runs). Both preallocated modes survived every such flood
  // (docs/design.md, "Hostile domain").
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
  q.resource_limits().allocated_samples = 1;
  // No requested lease (infinite, compatible with any writer's): a reader with a finite one
  // re-arms a liveliness timer for every sample it receives, which costs two wake-ups of the
  // participant's event thread per sample. On two cores that was a tenth of every lockstep
  // round. A dead or stopped peer is found by the participant lease instead (config().lease):
  // when it expires the peer's endpoints are unmatched, which is what MatchedPeers::gone() sees.
  // With a profile its reader setting is kept.
  if (profile_file_.empty()) q.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  return q;
}

}  // namespace mitl::transport
