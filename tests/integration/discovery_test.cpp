// Discovery without multicast (mitl/transport/discovery.hpp; docs/dds.md, "Discovery for many
// processes"): the case study over `mitl launch --discovery server` (Fast DDS: the world's
// participant is the Discovery Server, the agents its clients) and `--transport cyclone
// --discovery peers` (Cyclone static peers) gives the trace of simple discovery apart from "run",
// nothing of the run answers multicast discovery, and no process, shared-memory port segment or
// UDP port of the run is left behind; the deploy/dds files for hand-started runs say and do the
// same; bad combinations are bad input.
//
// Domains 1..9: no other test uses them (dds_bus 10..139, netns 70..79, launch 100..219, the
// transport unit tests 150..219, rogue 220..230).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/types/TypesBase.h>
#include <fastrtps/utils/IPLocator.h>

#include "support/process_watch.hpp"
#include "support/shell.hpp"
#include "support/shm_segments.hpp"
#include "support/trace_compare.hpp"

namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using namespace std::chrono_literals;
using mitl::testing::Child;
using mitl::testing::ProcessWatch;
using mitl::testing::slurp;

const std::string kCli = MITL_CLI;
const std::string kWorld = MITL_WORLD_EXE;
const std::string kHeavy = MITL_HEAVY_EXE;
const std::string kAgile = MITL_AGILE_EXE;
const std::string kScenario = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml";
const std::string kDeploy = std::string(MITL_SOURCE_DIR) + "/deploy/dds";
const std::vector<std::string> kRobots = {"R0", "R1", "R2", "R3", "R4"};
constexpr auto kRunBudget = 120s;

nlohmann::json load(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

/// The prefix Fast DDS's discovery server tools give server id 0 (and so do the world's).
rtps::GuidPrefix_t server_prefix() {
  rtps::GuidPrefix_t p;
  EXPECT_TRUE(rtps::get_server_client_default_guidPrefix(0, p));
  return p;
}

rtps::Locator_t udpv4(const std::string& ip, int port) {
  rtps::Locator_t l;
  rtps::IPLocator::setIPv4(l, ip);
  rtps::IPLocator::setPhysicalPort(l, static_cast<std::uint16_t>(port));
  return l;
}

/// A Fast DDS participant on the run's domain that records the mitl participants it discovers.
/// multicast(): simple discovery announced by multicast only (no unicast initial peers) from
/// participant index 100, so that it is found only by someone listening to multicast, and never
/// by accident by a world at index 0 or a client's unicast port. client(): a client of the
/// discovery server at 127.0.0.1:port that shares no topic with anyone.
class Probe final : public fdds::DomainParticipantListener {
 public:
  static std::unique_ptr<Probe> multicast(int domain) {
    auto qos = fdds::DomainParticipantFactory::get_instance()->get_default_participant_qos();
    auto& builtin = qos.wire_protocol().builtin;
    builtin.initialPeersList.clear();
    builtin.initialPeersList.push_back(udpv4("239.255.0.1", 7400 + 250 * domain));
    qos.wire_protocol().participant_id = 100;
    return std::unique_ptr<Probe>(new Probe(domain, qos));
  }
  static std::unique_ptr<Probe> client(int domain, int port) {
    auto qos = fdds::DomainParticipantFactory::get_instance()->get_default_participant_qos();
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
    rtps::RemoteServerAttributes server;
    server.guidPrefix = server_prefix();
    server.metatrafficUnicastLocatorList.push_back(udpv4("127.0.0.1", port));
    discovery.m_DiscoveryServers.push_back(server);
    return std::unique_ptr<Probe>(new Probe(domain, qos));
  }
  ~Probe() override {
    if (!participant_) return;
    (void)participant_->delete_contained_entities();
    (void)fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Probe(const Probe&) = delete;
  Probe& operator=(const Probe&) = delete;

  [[nodiscard]] bool ok() const { return participant_ != nullptr; }
  /// Names of every participant called mitl-... discovered so far.
  [[nodiscard]] std::set<std::string> seen() {
    std::lock_guard lock(mutex_);
    return seen_;
  }

  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    const std::string name = info.info.m_participantName.to_string();
    std::lock_guard lock(mutex_);
    if (name.rfind("mitl-", 0) == 0) seen_.insert(name);
  }

 private:
  Probe(int domain, fdds::DomainParticipantQos qos) {
    qos.name("discovery-test-probe");
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos, this,
                                                                                       fdds::StatusMask::none());
  }
  fdds::DomainParticipant* participant_ = nullptr;
  std::mutex mutex_;
  std::set<std::string> seen_;
};

/// UDP ports some socket of this network namespace is bound to (/proc/net/udp, udp6).
std::set<int> bound_udp_ports() {
  std::set<int> ports;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::istringstream lines(slurp(table));
    std::string line;
    std::getline(lines, line);  // header
    while (std::getline(lines, line)) {
      std::istringstream fields(line);
      std::string slot, local;
      if (!(fields >> slot >> local)) continue;
      const auto colon = local.rfind(':');
      if (colon != std::string::npos) ports.insert(std::stoi(local.substr(colon + 1), nullptr, 16));
    }
  }
  return ports;
}

/// A UDP port of 127.0.0.1 nobody holds now.
int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  EXPECT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// `text` with every "11811" (the port in deploy/dds/discovery_*.xml) replaced by `port`.
std::string with_port(std::string text, int port) {
  return std::regex_replace(text, std::regex("11811"), std::to_string(port));
}

class Discovery : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/mitl-discovery-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    shm_before_ = mitl::testing::shm_segments();
    const auto sim = mitl::testing::run_shell(kCli + " sim " + kScenario + " --out " + (dir_ / "sim").string());
    ASSERT_TRUE(sim.code == 0 || sim.code == 1) << sim.output;
    sim_code_ = sim.code;
    sim_ = load(dir_ / "sim" / "trace.json");
  }

  void TearDown() override {
    // Every process of every run is gone, and so is everything they held: the shared-memory
    // port segments of their domains, the UDP ports of those domains (7400 + 250 d ... + 249:
    // participants, Cyclone's world at index 0) and the discovery server's port.
    for (const auto& [name, pids] : pids_)
      for (const int pid : pids) EXPECT_NE(::kill(pid, 0), 0) << name << " (pid " << pid << ") outlived its run";
    const std::set<int> bound = bound_udp_ports();
    for (const int d : domains_) {
      for (const auto& s : mitl::testing::new_port_segments(shm_before_, d)) ADD_FAILURE() << s << " left in /dev/shm";
      for (int port = 7400 + 250 * d; port < 7400 + 250 * (d + 1); ++port)
        EXPECT_FALSE(bound.count(port)) << "UDP port " << port << " of domain " << d << " still bound";
    }
    for (const int port : ports_) EXPECT_FALSE(bound.count(port)) << "discovery server port " << port << " still bound";
    if (HasFailure()) {
      std::cerr << "logs kept in " << dir_ << "\n";
    } else {
      fs::remove_all(dir_);
    }
  }

  /// The k-th domain of this test (k < 3), in 1..9.
  int domain(int k) {
    const int d = 1 + static_cast<int>((::getpid() + 3 * k) % 9);
    domains_.insert(d);
    return d;
  }

  struct Run {
    int code = -1;
    std::string output;
    nlohmann::json trace;
  };

  /// Runs `mitl launch` of the case study on `domain` with `extra` options into dir_/name, and
  /// records every pid of its processes.
  Run launch(const std::string& name, int domain, const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {kCli, "launch", kScenario, "--out", (dir_ / name).string(), "--domain",
                                     std::to_string(domain)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    Run r;
    {
      Child c(argv, dir_ / (name + ".out"));
      ProcessWatch watch(c.pid());
      const auto code = c.wait(kRunBudget);
      if (!code) c.kill_group();
      watch.stop();
      for (const auto& [process, pids] : watch.seen()) pids_[name + "/" + process].insert(pids.begin(), pids.end());
      r.code = code.value_or(-1);
    }
    r.output = slurp(dir_ / (name + ".out"));
    if (fs::exists(dir_ / name / "trace.json")) r.trace = load(dir_ / name / "trace.json");
    return r;
  }

  /// The run is the case study as `mitl sim` runs it, with every robot in it.
  void expect_undisturbed(const Run& r) {
    EXPECT_EQ(r.code, sim_code_) << r.output;
    ASSERT_TRUE(r.trace.is_object()) << "no trace:\n" << r.output;
    EXPECT_EQ(r.trace["run"]["dropped"], nlohmann::json::array()) << r.trace["run"].dump();
    mitl::testing::expect_trace_equal_apart_from_run(sim_, r.trace);
  }

  fs::path dir_;
  std::set<std::string> shm_before_;
  int sim_code_ = -1;
  nlohmann::json sim_;
  std::set<int> domains_;
  std::set<int> ports_;
  std::map<std::string, std::set<int>> pids_;
};

const std::set<std::string> kEveryone = {"mitl-world",    "mitl-agent-R0", "mitl-agent-R1",
                                         "mitl-agent-R2", "mitl-agent-R3", "mitl-agent-R4"};

TEST_F(Discovery, ServerGivesTheSimpleDiscoveryTraceAndLeavesNothingBehind) {
  // Simple discovery first, which the multicast probe must hear: it is what shows that the probe
  // would notice a run that still discovers by multicast.
  const int simple_domain = domain(0);
  Run simple;
  std::set<std::string> heard_simple;
  {
    auto probe = Probe::multicast(simple_domain);
    ASSERT_TRUE(probe->ok());
    simple = launch("simple", simple_domain, {"--discovery", "simple"});
    heard_simple = probe->seen();
  }
  expect_undisturbed(simple);
  EXPECT_EQ(heard_simple, kEveryone) << "the multicast probe did not hear a simple-discovery run";

  const int server_domain = domain(1);
  Run server;
  std::set<std::string> heard_server;
  {
    auto probe = Probe::multicast(server_domain);
    ASSERT_TRUE(probe->ok());
    server = launch("server", server_domain, {"--discovery", "server"});
    heard_server = probe->seen();
  }
  expect_undisturbed(server);
  // Equal to the simple launch too, which is the comparison the mode promises.
  mitl::testing::expect_trace_equal_apart_from_run(simple.trace, server.trace);
  EXPECT_TRUE(heard_server.empty()) << "under --discovery server, " << *heard_server.begin()
                                    << " answered multicast discovery";
  // The server's port is the one launch picked and said.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(server.output, m, std::regex("discovery: server on 127\\.0\\.0\\.1:([0-9]+)")))
      << server.output;
  ports_.insert(std::stoi(m[1]));
}

TEST_F(Discovery, ServerClientsLearnOfTheWorldAlone) {
  // A client of the run's server that shares no topic learns of the world (the server) and of
  // no agent: the server passes on only participants with matching endpoints, so in the relay
  // pattern agents, which share no topic with each other, never hear of each other either.
  const int d = domain(0);
  const int port = free_udp_port();
  ports_.insert(port);
  Run r;
  std::set<std::string> heard;
  {
    auto probe = Probe::client(d, port);
    ASSERT_TRUE(probe->ok());
    r = launch("server", d, {"--discovery", "server", "--discovery-address", "127.0.0.1:" + std::to_string(port)});
    heard = probe->seen();
  }
  expect_undisturbed(r);
  EXPECT_NE(r.output.find("discovery: server on 127.0.0.1:" + std::to_string(port)), std::string::npos) << r.output;
  EXPECT_EQ(heard, std::set<std::string>{"mitl-world"});
}

TEST_F(Discovery, CyclonePeersGiveTheSimpleDiscoveryTraceWithoutMulticast) {
#ifndef MITL_HAVE_CYCLONE
  GTEST_SKIP() << "built without Cyclone DDS";
#else
  for (const std::string how : {"flag", "file"}) {
    // flag: --discovery peers (the world at participant index 0, agents announcing themselves to
    // it); file: deploy/dds/cyclone_peers.xml with simple discovery on the command line (every
    // process at an automatic index, announcing itself to the indices of 127.0.0.1).
    const int d = domain(how == "flag" ? 0 : 1);
    const std::vector<std::string> extra =
        how == "flag" ? std::vector<std::string>{"--transport", "cyclone", "--discovery", "peers"}
                      : std::vector<std::string>{"--transport", "cyclone", "--cyclone-config", kDeploy + "/cyclone_peers.xml"};
    Run r;
    std::set<std::string> heard;
    {
      auto probe = Probe::multicast(d);
      ASSERT_TRUE(probe->ok());
      r = launch("peers-" + how, d, extra);
      heard = probe->seen();
    }
    SCOPED_TRACE(how);
    expect_undisturbed(r);
    for (const auto& p : {std::string("world"), std::string("R0"), std::string("R3")})
      EXPECT_EQ(r.trace["run"]["vendors"][p], "cyclone") << p;
    EXPECT_TRUE(heard.empty()) << "static peers, yet " << *heard.begin() << " answered multicast discovery";
  }
#endif
}

/// The deploy/dds profiles of the discovery server say what their comments promise.
TEST(DiscoveryProfiles, ServerProfilesLoadAndSayWhatTheyPromise) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  for (const std::string file : {"discovery_server", "discovery_client", "discovery_server_hosts", "discovery_client_hosts"}) {
    SCOPED_TRACE(file);
    ASSERT_EQ(factory->load_XML_profiles_file(kDeploy + "/" + file + ".xml"), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    fdds::DomainParticipantQos q;
    const std::string profile = "mitl_ds_" + file.substr(std::string("discovery_").size()) + "_participant";
    ASSERT_EQ(factory->get_participant_qos_from_profile(profile, q), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    const bool hosts = file.find("_hosts") != std::string::npos;
    const rtps::Locator_t where = udpv4(hosts ? "10.0.0.1" : "127.0.0.1", 11811);
    const auto& builtin = q.wire_protocol().builtin;
    EXPECT_EQ(builtin.discovery_config.leaseDuration, eprosima::fastrtps::Duration_t(2, 0));
    EXPECT_EQ(builtin.discovery_config.discoveryServer_client_syncperiod, eprosima::fastrtps::Duration_t(0, 100'000'000));
    EXPECT_EQ(q.transport().use_builtin_transports, !hosts);
    if (hosts) {
      EXPECT_EQ(q.transport().user_transports.size(), 1u);  // UDPv4 alone
    }
    if (file.find("server") != std::string::npos) {
      EXPECT_EQ(builtin.discovery_config.discoveryProtocol, rtps::DiscoveryProtocol_t::SERVER);
      EXPECT_EQ(q.wire_protocol().prefix, server_prefix());
      ASSERT_EQ(builtin.metatrafficUnicastLocatorList.size(), 1u);
      EXPECT_EQ(*builtin.metatrafficUnicastLocatorList.begin(), where);
    } else {
      EXPECT_EQ(builtin.discovery_config.discoveryProtocol, rtps::DiscoveryProtocol_t::CLIENT);
      ASSERT_EQ(builtin.discovery_config.m_DiscoveryServers.size(), 1u);
      const auto& server = builtin.discovery_config.m_DiscoveryServers.front();
      EXPECT_EQ(server.guidPrefix, server_prefix());
      ASSERT_EQ(server.metatrafficUnicastLocatorList.size(), 1u);
      EXPECT_EQ(*server.metatrafficUnicastLocatorList.begin(), where);
    }
  }
}

/// A run started by hand with the one-host profiles (the world with discovery_server.xml, every
/// agent with discovery_client.xml, on a free port instead of 11811 so that tests on one machine
/// cannot collide) is the undisturbed run, and nothing answers multicast discovery.
TEST_F(Discovery, HandStartedRunWithTheServerProfiles) {
  const int d = domain(0);
  const int port = free_udp_port();
  ports_.insert(port);
  for (const std::string role : {"server", "client"})
    std::ofstream(dir_ / (role + ".xml")) << with_port(slurp(kDeploy + "/discovery_" + role + ".xml"), port);
  ASSERT_EQ(::setenv("MITL_RUN_ID", "0123456789abcdef0123456789abcdef", 1), 0);
  const std::string domain_arg = std::to_string(d);
  std::set<std::string> heard;
  std::optional<int> world_code;
  std::map<std::string, std::optional<int>> agent_codes;
  {
    auto probe = Probe::multicast(d);
    ASSERT_TRUE(probe->ok());
    Child world({kWorld, "--scenario", kScenario, "--out", (dir_ / "hand").string(), "--domain", domain_arg, "--profile",
                 (dir_ / "server.xml").string()},
                dir_ / "world.log");
    pids_["world"].insert(world.pid());
    std::vector<std::unique_ptr<Child>> agents;
    for (const auto& r : kRobots) {
      agents.push_back(std::make_unique<Child>(
          std::vector<std::string>{r == "R0" ? kAgile : kHeavy, "--scenario", kScenario, "--robot", r, "--domain",
                                   domain_arg, "--profile", (dir_ / "client.xml").string()},
          dir_ / (r + ".log")));
      pids_[r].insert(agents.back()->pid());
    }
    world_code = world.wait(kRunBudget);
    for (std::size_t i = 0; i < agents.size(); ++i) agent_codes[kRobots[i]] = agents[i]->wait(20s);
    heard = probe->seen();
  }
  ::unsetenv("MITL_RUN_ID");
  ASSERT_TRUE(world_code) << "the world did not finish:\n" << slurp(dir_ / "world.log");
  EXPECT_EQ(*world_code, sim_code_) << slurp(dir_ / "world.log");
  for (const auto& [r, code] : agent_codes) EXPECT_EQ(code, std::optional<int>(0)) << r << ": " << slurp(dir_ / (r + ".log"));
  ASSERT_TRUE(fs::exists(dir_ / "hand" / "trace.json")) << slurp(dir_ / "world.log");
  const auto trace = load(dir_ / "hand" / "trace.json");
  EXPECT_EQ(trace["run"]["dropped"], nlohmann::json::array());
  mitl::testing::expect_trace_equal_apart_from_run(sim_, trace);
  EXPECT_TRUE(heard.empty()) << *heard.begin() << " answered multicast discovery";
}

TEST_F(Discovery, BadCombinationsAreBadInput) {
  const std::string launch = kCli + " launch " + kScenario + " --out " + (dir_ / "bad").string() + " --domain " +
                             std::to_string(domain(0)) + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--discovery server --transport cyclone", "--discovery peers"},
      {"--discovery peers --transport fastdds", "--discovery server"},
      {"--discovery server --transport mixed", "cannot serve Cyclone"},
      {"--discovery peers --transport mixed", "cannot reach Fast DDS"},
      {"--discovery server --security " + dir_.string(), "not supported with the discovery server"},
      {"--discovery server --discovery-address localhost:11811", "A.B.C.D:PORT"},
      {"--discovery server --discovery-address 127.0.0.1:70000", "A.B.C.D:PORT"},
      {"--discovery peers --transport cyclone --discovery-address 127.0.0.1:7410", "host alone"},
      {"--discovery-address 127.0.0.1:11811", "takes no address"},
      {"--discovery bogus", "bogus"},
  };
  for (const auto& [flags, says] : cases) {
    const auto r = mitl::testing::run_shell(launch + flags);
    EXPECT_EQ(r.code, 2) << flags << ": " << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << flags << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "bad" / "logs" / "world.log")) << flags << ": a process was started";
  }
  // The processes check the same before they create anything (exit 2, not 70).
  ASSERT_EQ(::setenv("MITL_RUN_ID", "0123456789abcdef0123456789abcdef", 1), 0);
  const std::vector<std::pair<std::string, std::string>> process_cases = {
      {kWorld + " --scenario " + kScenario + " --out " + (dir_ / "bad").string() + " --discovery server --transport cyclone",
       "Cyclone DDS does not speak"},
      {kWorld + " --scenario " + kScenario + " --out " + (dir_ / "bad").string() +
           " --discovery server --discovery-address 1.2.3.4",
       "A.B.C.D:PORT"},
      {kHeavy + " --scenario " + kScenario + " --robot R1 --discovery peers", "static peer list"},
      {kHeavy + " --scenario " + kScenario + " --robot R1 --discovery server --security " + dir_.string(),
       "not supported with the discovery server"},
      {kAgile + " --scenario " + kScenario + " --robot R0 --discovery-address 127.0.0.1", "takes no address"},
  };
  for (const auto& [cmd, says] : process_cases) {
    const auto r = mitl::testing::run_shell(cmd);
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << cmd << ": " << r.output;
  }
  ::unsetenv("MITL_RUN_ID");
}

}  // namespace
