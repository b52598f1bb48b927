#include "cyclone_participant.hpp"
#include "mitl/protocol/wire_limits.hpp"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <utility>

#include "cyclone_qos.hpp"
#include "mitl/base/error.hpp"
#include "mitl/protocol/log.hpp"
#include "mitl/transport/transport_error.hpp"

// Where the DDS Security plugins are. Cyclone dlopen()s them by name, and Debian installs them
// in a directory of their own (/usr/lib/<arch>/libddsc0debian) that is on no search path, so
// transport/cyclone/CMakeLists.txt passes the paths CycloneDDS's CMake package records. Without
// them (another packaging): the plain names, which dlopen finds on the library path.
#ifndef MITL_CYCLONE_SECURITY_AUTH_LIBRARY
#define MITL_CYCLONE_SECURITY_AUTH_LIBRARY "dds_security_auth"
#endif
#ifndef MITL_CYCLONE_SECURITY_AC_LIBRARY
#define MITL_CYCLONE_SECURITY_AC_LIBRARY "dds_security_ac"
#endif
#ifndef MITL_CYCLONE_SECURITY_CRYPTO_LIBRARY
#define MITL_CYCLONE_SECURITY_CRYPTO_LIBRARY "dds_security_crypto"
#endif

namespace mitl::transport::cyclone {

/// One use of a process-wide Cyclone domain; the last one deletes it.
class DomainLease {
 public:
  /// Creates domain `id` with `config`, or joins it when this process already runs it with the
  /// same configuration. Throws InvalidArgument for another configuration, TransportError when
  /// Cyclone refuses the configuration.
  DomainLease(dds_domainid_t id, std::string config) : id_(id) {
    std::lock_guard lock(mutex());
    auto it = domains().find(id);
    if (it != domains().end()) {
      if (it->second.config != config) {
        throw InvalidArgument("Cyclone DDS domain " + std::to_string(id) +
                              " already runs in this process with another configuration (Cyclone configures the "
                              "network per domain and process)");
      }
      ++it->second.users;
      return;
    }
    dds_entity_t domain = dds_create_domain(id, config.c_str());
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
      // Created by someone else in this process (dds_create_participant on a domain without a
      // dds_create_domain first): its configuration stays, and so does the domain.
      protocol::log_line("Cyclone DDS domain " + std::to_string(id) +
                         " was created outside the transport; its configuration is used");
      domain = 0;
    } else if (domain < 0) {
      throw TransportError("Cyclone DDS refuses the configuration of domain " + std::to_string(id) + " (" +
                           dds_strretcode(domain) + "; its log on stderr says why): " + describe(config));
    }
    domains().emplace(id, Entry{domain, std::move(config), 1});
  }

  ~DomainLease() {
    std::lock_guard lock(mutex());
    auto it = domains().find(id_);
    if (it == domains().end() || --it->second.users > 0) return;
    // Deleting a domain deletes every participant in it; all of ours are gone by now.
    if (it->second.entity > 0) (void)dds_delete(it->second.entity);
    domains().erase(it);
  }

  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

 private:
  struct Entry {
    dds_entity_t entity;  ///< 0: not ours to delete
    std::string config;
    int users;
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::map<dds_domainid_t, Entry>& domains() {
    static std::map<dds_domainid_t, Entry> d;
    return d;
  }
  /// A configuration for an error message: file names as they are, XML as "built-in".
  static std::string describe(const std::string& config) {
    return config.rfind('<', 0) == 0 ? std::string("the built-in configuration") : config;
  }

  dds_domainid_t id_;
};

namespace {

/// The Cyclone configuration string for `config`: a file URI, $CYCLONEDDS_URI (already in
/// Cyclone's syntax: URIs and XML fragments, comma separated) or the built-in XML.
std::string domain_config(const DdsConfig& config) {
  if (!config.cyclone_config.empty()) {
    std::error_code ec;
    const std::filesystem::path path = std::filesystem::absolute(config.cyclone_config, ec);
    if (ec || !std::filesystem::is_regular_file(path, ec)) {
      throw InvalidArgument("Cyclone DDS configuration file '" + config.cyclone_config + "' does not exist");
    }
    // Cyclone splits its configuration string at commas (a list of files and XML fragments).
    if (path.string().find(',') != std::string::npos) {
      throw InvalidArgument("Cyclone DDS configuration file '" + path.string() + "': Cyclone cannot open a path with a comma");
    }
    return "file://" + path.string();
  }
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri && *uri) return uri;
  return CycloneParticipant::built_in_config();
}

/// The security files of `config` exist (Cyclone would only say that participant creation
/// failed); throws InvalidArgument naming the first one missing.
void check_security_files(const DdsConfig& config) {
  if (config.security_identity.empty()) throw InvalidArgument("DDS security: no identity given");
  const std::string& id = config.security_identity;
  for (const std::string& leaf : {std::string("ca.pem"), std::string("governance.p7s"), id + ".cert.pem",
                                  id + ".key.pem", id + ".permissions.p7s"}) {
    const auto path = std::filesystem::path(config.security_dir) / leaf;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      throw InvalidArgument("DDS security: " + path.string() + " is missing (deploy/dds/security/make_pki.sh makes it)");
    }
  }
}

/// The DDS Security 1.1 built-in plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC) with the
/// same files as Fast DDS uses, as participant QoS properties. The names are the spec's
/// (dds.sec.auth.identity_ca, ...), not Fast DDS's builtin.PKI-DH.* ones; Cyclone also insists on
/// the library path, init and finalize entries of all three plugins.
void enable_security(dds_qos_t* qos, const DdsConfig& config) {
  const auto file = [&](const std::string& leaf) {
    // "file:" + an absolute path; Cyclone's plugins also accept "file://" but not a relative
    // path's meaning to change with the working directory.
    return "file:" + std::filesystem::absolute(std::filesystem::path(config.security_dir) / leaf).string();
  };
  const std::string& id = config.security_identity;
  const std::pair<const char*, std::string> props[] = {
      {"dds.sec.auth.library.path", MITL_CYCLONE_SECURITY_AUTH_LIBRARY},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.auth.identity_ca", file("ca.pem")},
      {"dds.sec.auth.identity_certificate", file(id + ".cert.pem")},
      {"dds.sec.auth.private_key", file(id + ".key.pem")},
      {"dds.sec.access.library.path", MITL_CYCLONE_SECURITY_AC_LIBRARY},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.access.permissions_ca", file("ca.pem")},
      {"dds.sec.access.governance", file("governance.p7s")},
      {"dds.sec.access.permissions", file(id + ".permissions.p7s")},
      {"dds.sec.crypto.library.path", MITL_CYCLONE_SECURITY_CRYPTO_LIBRARY},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
  };
  for (const auto& [name, value] : props) dds_qset_prop(qos, name, value.c_str());
}

}  // namespace

std::string CycloneParticipant::built_in_config() {
  // Id="any": the configuration applies to whichever domain dds_create_domain() names.
  // SPDPInterval: participants announce themselves every 100 ms instead of every 30 s. Two
  // start-up races between Fast DDS and Cyclone are otherwise repaired only a second later
  // (shared/notes/dds.md); Cyclone also then stops repeating its directed SPDP replies, which
  // the periodic announcement makes redundant. It does not set the lease (QoS does).
  // SharedMemory off: Debian's Cyclone is built with iceoryx, which needs a RouDi daemon.
  return "<CycloneDDS><Domain Id=\"any\">"
         "<Discovery><SPDPInterval>100 ms</SPDPInterval></Discovery>"
         "<SharedMemory><Enable>false</Enable></SharedMemory>"
         "</Domain></CycloneDDS>";
}

std::string CycloneParticipant::limits_config() {
  // MaxSampleSize: Cyclone drops a sample whose announced size is larger before it reassembles
  // or stores any of it (q_receive.c, drop_oversize), for every topic of the domain; no sample
  // of the protocol is larger (wire_limits.hpp), discovery's are far smaller.
  return "<CycloneDDS><Domain Id=\"any\"><Internal><MaxSampleSize>" +
         std::to_string(protocol::kMaxStreamSampleBytes) + "B</MaxSampleSize></Internal></Domain></CycloneDDS>";
}

std::string CycloneParticipant::peers_config(const DdsConfig& config, DiscoveryRole role) {
  std::string error;
  const auto address = parse_discovery_address(Discovery::Peers, config.discovery_address, error);
  if (!address) throw InvalidArgument("Cyclone DDS: " + error);
  // AllowMulticast false: SPDP, SEDP and data all unicast; a participant then announces itself
  // only to its peers and to the participants it has heard from (Cyclone adds those to its
  // discovery set when they cannot be reached by multicast), which is what lets the world
  // answer agents it was never told about.
  std::string discovery;
  if (role == DiscoveryRole::Hub) {
    // Index 0: the one port every agent is told (peers_hub_port). No agent takes an index, so
    // it is free unless another run uses this domain.
    discovery = "<ParticipantIndex>0</ParticipantIndex>";
  } else {
    // "none": ports from the kernel, so that agents never compete with each other or with the
    // world for indices, and no MaxAutoParticipantIndex bounds how many there are per host.
    // Nobody needs to know them in advance: the world learns them from the agent's SPDP.
    discovery = "<ParticipantIndex>none</ParticipantIndex><Peers><Peer Address=\"" + address->host + ":" +
                std::to_string(peers_hub_port(config.domain_id)) + "\"/></Peers>";
  }
  return "<CycloneDDS><Domain Id=\"any\"><General><AllowMulticast>false</AllowMulticast></General><Discovery>" +
         discovery + "</Discovery></Domain></CycloneDDS>";
}

CycloneParticipant::CycloneParticipant(const DdsConfig& config, const std::string& name, DiscoveryRole role) {
  if (config.lease.count() <= 0 || config.announcement.count() <= 0 || config.announcement >= config.lease) {
    throw InvalidArgument("DDS liveliness: need 0 < announcement < lease");
  }
  if (config.domain_id < 0 || config.domain_id > 232) {
    throw InvalidArgument("DDS domain id " + std::to_string(config.domain_id) + " outside 0..232");
  }
  if (!config.security_dir.empty()) check_security_files(config);
  if (const std::string e = discovery_error(Vendor::Cyclone, config.discovery, config.discovery_address,
                                            !config.security_dir.empty());
      !e.empty()) {
    throw InvalidArgument("Cyclone DDS: " + e);
  }
  std::string domain_configuration = domain_config(config);
  // Cyclone reads a comma-separated list of files and fragments in order, later settings
  // overriding earlier ones, so the peers settings win over whatever the file says.
  if (config.discovery == Discovery::Peers) domain_configuration += "," + peers_config(config, role);
  domain_configuration += "," + limits_config();
  const auto domain_id = static_cast<dds_domainid_t>(config.domain_id);
  try {
    domain_ = std::make_unique<DomainLease>(domain_id, std::move(domain_configuration));
  } catch (const TransportError& e) {
    if (config.discovery != Discovery::Peers || role != DiscoveryRole::Hub) throw;
    // The usual cause: another participant on this host and domain holds index 0's port (a Fast
    // DDS participant takes it by default).
    throw TransportError(std::string(e.what()) + "; under peers discovery the world needs participant index 0, UDP " +
                         std::to_string(peers_hub_port(config.domain_id)) + "-" +
                         std::to_string(peers_hub_port(config.domain_id) + 1) +
                         ", free on this host (another participant on domain " + std::to_string(config.domain_id) +
                         "?)");
  }

  QosPtr qos(dds_create_qos());
  // Cyclone takes the participant lease (DDSI's participant lease duration, what every other
  // participant waits before declaring it gone) from the participant's liveliness QoS; it
  // overrides the configuration's Discovery/LeaseDuration. DdsConfig::announcement has no
  // counterpart: Cyclone announces at 0.8 lease or the SPDP interval, whichever is shorter.
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, to_duration(config.lease));
  dds_qset_entity_name(qos.get(), name.c_str());
  if (!config.security_dir.empty()) enable_security(qos.get(), config);
  const dds_entity_t p = dds_create_participant(domain_id, qos.get(), nullptr);
  if (p < 0) {
    domain_.reset();
    throw TransportError("cannot create Cyclone DDS participant '" + name + "' on domain " +
                         std::to_string(config.domain_id) + ": " + dds_strretcode(p) +
                         (config.security_dir.empty() ? "" : " (DDS Security: see Cyclone's log on stderr)"));
  }
  participant_ = p;
  dds_guid_t guid;
  if (const dds_return_t rc = dds_get_guid(participant_, &guid); rc != DDS_RETCODE_OK) {
    close();
    throw TransportError(std::string("cannot read the GUID of a Cyclone DDS participant: ") + dds_strretcode(rc));
  }
  // dds_get_guid gives the GUID in network (RTPS wire) byte order, as Fast DDS's GuidPrefix_t.
  for (std::size_t i = 0; i < id_.bytes.size(); ++i) id_.bytes[i] = guid.v[i];
}

CycloneParticipant::~CycloneParticipant() { close(); }

dds_entity_t CycloneParticipant::topic(const std::string& name, const dds_topic_descriptor_t& type) const {
  const dds_entity_t t = dds_create_topic(participant_, &type, name.c_str(), nullptr, nullptr);
  if (t < 0) {
    throw TransportError("cannot create Cyclone DDS topic " + name + " (" + type.m_typename + "): " + dds_strretcode(t));
  }
  return t;
}

void CycloneParticipant::close() {
  if (participant_ > 0) {
    if (const dds_return_t rc = dds_delete(participant_); rc != DDS_RETCODE_OK) {
      protocol::log_line(std::string("could not delete a Cyclone DDS participant: ") + dds_strretcode(rc));
    }
    participant_ = 0;
  }
  domain_.reset();
}

}  // namespace mitl::transport::cyclone
