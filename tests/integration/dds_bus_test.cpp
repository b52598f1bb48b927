// DdsBus (this process, the world) against real agent processes (mitl_dds_echo_agent, one
// per robot) over Fast DDS: lockstep rounds, drop detection after kill -9, clean shutdown, no
// orphan processes, and /dev/shm cleaned after a kill -9 (`fastdds shm clean`).
//
// Cleaning after kill -9: a killed participant cannot unlink its shared-memory segments, so
// they stay in /dev/shm; `fastdds shm clean` removes segments no live process holds. A clean
// exit (entities deleted, as DdsBus/DdsWorldLink destructors do) leaves nothing behind.
#include <gtest/gtest.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <sys/file.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "run_entities.hpp"
#include "mitl/protocol/run_proof.hpp"
#include "mitl/base/error.hpp"
#include "mitl/transport/dds_bus.hpp"
#include "participant_factory.hpp"
#include "support/process_watch.hpp"

namespace mitl::transport {
namespace {
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kRoster{"R1", "R2"};
constexpr GridSize kGrid{10, 10};

using mitl::testing::Child;

/// True when no process with this pid exists any more (reaped, not a zombie).
bool gone(pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; }

/// The exit code, 128 + signal when killed, -1 while it still runs.
int exit_code(std::optional<int> code) { return code.value_or(-1); }

/// Entries of /dev/shm that Fast DDS's shared-memory transport created.
std::vector<std::string> fastdds_shm_entries() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string n = e.path().filename().string();
    if (n.find("fastrtps_") != std::string::npos) names.push_back(n);
  }
  return names;
}

/// The SHM port number in "fastrtps_port<N>", "fastrtps_port<N>_el", "sem.fastrtps_port<N>_mutex".
std::optional<int> shm_port(const std::string& name) {
  const auto at = name.find("fastrtps_port");
  if (at == std::string::npos) return std::nullopt;
  std::size_t end = at + 13;
  while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end]))) ++end;
  if (end == at + 13) return std::nullopt;
  return std::stoi(name.substr(at + 13, end - at - 13));
}

/// SHM ports follow the UDP port mapping: domain d owns 7400 + 250 d ... + 249.
bool port_of_domain(int port, int domain) { return port >= 7400 + 250 * domain && port < 7400 + 250 * (domain + 1); }

/// A lock file no live process holds: its segment or port is a zombie.
bool unlocked(const std::string& lock_name) {
  const int fd = ::open(("/dev/shm/" + lock_name).c_str(), O_RDWR);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

/// Cleans /dev/shm after a kill -9 in `domain` and returns what is still left of that domain.
/// `fastdds shm clean` removes segments and ports whose owner died (their "_el" lock file is
/// unlocked). It misses port files of peers that exited cleanly while the killed process still
/// held a reference: those have no "_el" file, so the tool never looks at them. No process of
/// this test's domain is left, so they are removed here, for that domain's port range only.
std::vector<std::string> clean_shm_after_kill(int domain) {
  EXPECT_EQ(std::system("fastdds shm clean >/dev/null 2>&1"), 0);
  for (const std::string& n : fastdds_shm_entries()) {
    if (n.size() > 3 && n.compare(n.size() - 3, 3, "_el") == 0 && unlocked(n)) {
      ADD_FAILURE() << "zombie left by fastdds shm clean: " << n;
    }
  }
  std::vector<std::string> left;
  for (const std::string& n : fastdds_shm_entries()) {
    auto port = shm_port(n);
    if (!port || !port_of_domain(*port, domain)) continue;
    const std::string lock = "fastrtps_port" + std::to_string(*port) + "_el";
    if (std::filesystem::exists("/dev/shm/" + lock) && !unlocked(lock)) {
      left.push_back(n);  // held by a live process: not ours to remove
      continue;
    }
    std::filesystem::remove("/dev/shm/" + n);
  }
  return left;
}

class DdsBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv(kProfileEnvVar);
    // Separate domains keep parallel ctest processes apart; the run's secret rejects any stray.
    domain_ = 10 + static_cast<int>(::getpid() % 130);
  }

  BusOptions options(const std::string& profile = "") const {
    BusOptions o;
    o.dds.domain_id = domain_;
    o.dds.profile_file = profile;
    o.roster = kRoster;
    o.grid = kGrid;
    o.secret = secret_;
    o.tick_deadline = 2000ms;
    return o;
  }

  std::vector<std::string> agent_args(const std::string& robot, const std::string& profile = "",
                                      int timeout_ms = 10000) const {
    std::vector<std::string> a{MITL_DDS_ECHO_AGENT, "--robot", robot, "--roster", "R1,R2",
                               "--domain", std::to_string(domain_), "--rows", "10", "--cols", "10",
                               "--run-id", secret_.hex(), "--timeout-ms", std::to_string(timeout_ms)};
    if (!profile.empty()) {
      a.push_back("--profile");
      a.push_back(profile);
    }
    return a;
  }

  /// Observations of tick t: R1 walks down column 0, R2 along row 0; every third tick R1 gets
  /// a request from R2 (seq 1000 + t).
  static std::map<std::string, Observation> observations(Tick t) {
    Observation r1;
    r1.tick = t;
    r1.cell = {static_cast<int>(t % 10), 0};
    r1.linked = {"R2"};
    if (t % 3 == 0) {
      RadioMessage m;
      m.sender = "R2";
      m.recipient = "R1";
      m.seq = static_cast<std::uint32_t>(1000 + t);
      m.kind = MessageKind::Requests;
      m.requests = {{"R2", "R1", "F[0,4] R1@(2,2)"}};
      r1.inbox.push_back(m);
    }
    Observation r2;
    r2.tick = t;
    r2.cell = {0, static_cast<int>(t % 10)};
    r2.linked = {"R1"};
    return {{"R1", r1}, {"R2", r2}};
  }

  int domain_ = 0;
  /// Drawn the way `mitl launch` draws it, fresh for every test.
  RunSecret secret_ = RunSecret::generate();
};

TEST_F(DdsBusTest, FiftyRoundsWithTwoAgentProcesses) {
  DdsBus bus(options());
  Child r1(agent_args("R1"));
  Child r2(agent_args("R2"));
  ASSERT_TRUE(bus.wait_for_agents(15s).empty()) << "agents did not come up";
  EXPECT_EQ(bus.agent_pid("R1"), r1.pid());
  EXPECT_EQ(bus.agent_pid("R2"), r2.pid());

  const auto t0 = Clock::now();
  for (Tick t = 0; t < 50; ++t) {
    const auto obs = observations(t);
    const auto decisions = bus.round(t, obs);
    ASSERT_EQ(decisions.size(), 2u) << "tick " << t;
    for (const auto& [name, d] : decisions) {
      EXPECT_EQ(d.tick, t);
      EXPECT_EQ(d.next, obs.at(name).cell) << name << " tick " << t;
    }
    const Decision& d1 = decisions.at("R1");
    std::size_t acks = 0;
    std::size_t requests = 0;
    for (const RadioMessage& m : d1.outbox) {
      EXPECT_EQ(m.sender, "R1");
      if (m.kind == MessageKind::Ack) {
        ++acks;
        EXPECT_EQ(m.recipient, "R2");
        EXPECT_EQ(m.ack_seq, 1000 + t);
        EXPECT_EQ(m.accepted, std::vector<bool>{true});
      } else {
        ++requests;
        ASSERT_EQ(m.requests.size(), 1u);
        EXPECT_EQ(m.requests[0].formula, "F[0,5] R2@" + to_string(obs.at("R1").cell));
      }
    }
    EXPECT_EQ(acks, t % 3 == 0 ? 1u : 0u) << "tick " << t;
    EXPECT_EQ(requests, t % 10 == 0 ? 1u : 0u) << "tick " << t;
  }
  const auto per_round = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0) / 50;
  std::printf("[ dds ] 50 lockstep rounds, 2 agent processes: %lld us per round\n",
              static_cast<long long>(per_round.count()));
  EXPECT_TRUE(bus.dropped().empty());

  bus.finish(50);
  EXPECT_EQ(exit_code(r1.wait(5s)), 0) << "R1 should exit on 'run ended'";
  EXPECT_EQ(exit_code(r2.wait(5s)), 0) << "R2 should exit on 'run ended'";
  EXPECT_TRUE(gone(r1.pid()));
  EXPECT_TRUE(gone(r2.pid()));
}

/// Runs 5 rounds, kill -9s R2, and checks the next round reports it missing in time.
void kill_and_check(DdsBus& bus, Child& r1, Child& r2, std::chrono::milliseconds limit,
                    const std::function<std::map<std::string, Observation>(Tick)>& obs) {
  ASSERT_TRUE(bus.wait_for_agents(15s).empty()) << "agents did not come up";
  for (Tick t = 0; t < 5; ++t) ASSERT_EQ(bus.round(t, obs(t)).size(), 2u);

  r2.signal(SIGKILL);
  const auto t0 = Clock::now();
  const auto decisions = bus.round(5, obs(5));
  const auto elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0);
  std::printf("[ dds ] kill -9 of R2 reported after %lld ms\n", static_cast<long long>(elapsed.count()));
  EXPECT_EQ(decisions.count("R1"), 1u);
  EXPECT_EQ(decisions.count("R2"), 0u);
  EXPECT_LT(elapsed, limit);
  EXPECT_EQ(bus.dropped(), std::vector<std::string>{"R2"});
  EXPECT_EQ(exit_code(r2.wait(1s)), 128 + SIGKILL);

  // A dropped robot is not waited for again, even when the world still lists it.
  const auto t1 = Clock::now();
  const auto after = bus.round(6, obs(6));
  EXPECT_LT(Clock::now() - t1, 500ms);
  EXPECT_EQ(after.count("R1"), 1u);
  EXPECT_EQ(after.count("R2"), 0u);

  bus.finish(7);
  EXPECT_EQ(exit_code(r1.wait(5s)), 0);
  EXPECT_TRUE(gone(r1.pid()));
  EXPECT_TRUE(gone(r2.pid()));
}

TEST_F(DdsBusTest, KilledAgentIsReportedMissingWithinThreeSeconds) {
  {
    DdsBus bus(options());
    Child r1(agent_args("R1"));
    Child r2(agent_args("R2"));
    kill_and_check(bus, r1, r2, 3000ms, observations);
  }
  // Every process of this domain is gone now; the killed one could not release its segments.
  if (std::system("command -v fastdds >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "fastdds CLI not installed: cannot clean /dev/shm after kill -9";
  }
  EXPECT_EQ(clean_shm_after_kill(domain_), std::vector<std::string>{});
}

TEST_F(DdsBusTest, ShortLeaseProfileDetectsKillFaster) {
  const std::string profile = std::string(MITL_DDS_PROFILE_DIR) + "/short_lease.xml";
  {
    BusOptions o = options(profile);
    o.tick_deadline = 5000ms;  // so that liveliness (1 s lease), not the deadline, reports the kill
    DdsBus bus(o);
    Child r1(agent_args("R1", profile));
    Child r2(agent_args("R2", profile));
    kill_and_check(bus, r1, r2, 2000ms, observations);
  }
  if (std::system("command -v fastdds >/dev/null 2>&1") == 0) {
    EXPECT_EQ(clean_shm_after_kill(domain_), std::vector<std::string>{});
  }
}

TEST_F(DdsBusTest, DriveAdvancesOnTheListenerThreadAndDropsAKilledAgent) {
  DdsBus bus(options());
  Child r1(agent_args("R1"));
  Child r2(agent_args("R2"));
  ASSERT_TRUE(bus.wait_for_agents(15s).empty()) << "agents did not come up";

  constexpr Tick kKillAt = 20;
  constexpr Tick kLast = 30;
  const std::thread::id caller = std::this_thread::get_id();
  int on_caller = 0;
  Tick tick = 0;
  std::optional<Clock::time_point> killed_at;
  std::optional<std::chrono::milliseconds> reported_after;
  std::vector<std::size_t> sizes;
  bus.drive(AgentBus::Round{0, observations(0)}, [&](const std::map<std::string, Decision>& decisions) {
    if (std::this_thread::get_id() == caller) ++on_caller;
    sizes.push_back(decisions.size());
    for (const auto& [name, d] : decisions) {
      EXPECT_EQ(d.tick, tick) << name;
      EXPECT_EQ(d.next, observations(tick).at(name).cell) << name << " tick " << tick;
    }
    if (killed_at && !reported_after) {
      reported_after = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - *killed_at);
    }
    if (tick == kKillAt) {
      r2.signal(SIGKILL);
      killed_at = Clock::now();
    }
    if (tick == kLast) return std::optional<AgentBus::Round>{};
    ++tick;
    // R2 stays listed, as in the world: the bus drops it and then no longer waits for it.
    return std::optional<AgentBus::Round>(AgentBus::Round{tick, observations(tick)});
  });
  ASSERT_EQ(tick, kLast);
  ASSERT_EQ(sizes.size(), static_cast<std::size_t>(kLast + 1));
  for (Tick t = 0; t <= kKillAt; ++t) EXPECT_EQ(sizes[static_cast<std::size_t>(t)], 2u) << "tick " << t;
  for (Tick t = kKillAt + 1; t <= kLast; ++t) EXPECT_EQ(sizes[static_cast<std::size_t>(t)], 1u) << "tick " << t;
  ASSERT_TRUE(reported_after.has_value());
  std::printf("[ dds ] drive: kill -9 of R2 reported after %lld ms; %d of %d rounds advanced on the caller\n",
              static_cast<long long>(reported_after->count()), on_caller, static_cast<int>(kLast + 1));
  EXPECT_LT(*reported_after, 3000ms);
  EXPECT_EQ(bus.dropped(), std::vector<std::string>{"R2"});
  // Rounds that completed with every decision were advanced by the listener that took the last
  // one. The caller closes the round that waited for the killed robot, and it may win the race
  // for a round that completed just as something else woke it (an agent's first status).
  EXPECT_LE(on_caller, 3);

  bus.finish(kLast + 1);
  EXPECT_EQ(exit_code(r1.wait(5s)), 0);
  EXPECT_EQ(exit_code(r2.wait(1s)), 128 + SIGKILL);
}

TEST_F(DdsBusTest, DriveRethrowsWhatAdvanceThrowsAndTheRunCanStillEnd) {
  DdsBus bus(options());
  Child r1(agent_args("R1"));
  Child r2(agent_args("R2"));
  ASSERT_TRUE(bus.wait_for_agents(15s).empty()) << "agents did not come up";
  Tick tick = 0;
  EXPECT_THROW(bus.drive(AgentBus::Round{0, observations(0)},
                         [&](const std::map<std::string, Decision>& decisions) -> std::optional<AgentBus::Round> {
                           EXPECT_EQ(decisions.size(), 2u);
                           if (tick == 3) throw std::runtime_error("world failed");
                           ++tick;
                           return AgentBus::Round{tick, observations(tick)};
                         }),
               std::runtime_error);
  EXPECT_EQ(tick, 3);
  // A round whose observations are misused is refused before anything is published.
  EXPECT_THROW(bus.drive(AgentBus::Round{4, observations(5)}, [](const auto&) { return std::nullopt; }),
               InvalidArgument);
  // The bus is still usable: one more round, then the end of the run.
  EXPECT_EQ(bus.round(4, observations(4)).size(), 2u);
  EXPECT_TRUE(bus.dropped().empty());
  bus.finish(5);
  EXPECT_EQ(exit_code(r1.wait(5s)), 0);
  EXPECT_EQ(exit_code(r2.wait(5s)), 0);
}

/// A participant that is not the world but writes on R1's observation topic what the world
/// would: the run's tag (anyone can read it off the wire once the run has started), valid
/// content, but no proof that it knows the run's secret.
class Impostor {
 public:
  Impostor(int domain, const RunSecret& secret) : tag_(protocol::run_tag(secret)) {
    DdsConfig config;
    config.domain_id = domain;
    factory_ = std::make_unique<ParticipantFactory>(config);
    participant_ = factory_->create("impostor");
    const detail::RunEntities e = detail::create_run_entities(*participant_, "impostor");
    auto* topic = detail::make_topic(*participant_, detail::obs_topic("R1"), e.obs_type);
    writer_ = e.publisher->create_datawriter(topic, factory_->writer_qos(*e.publisher, TopicKind::Stream));
    if (!writer_) throw TransportError("impostor: no writer");
  }
  /// A tick-0 observation of R1 with `status` (0 running, 1 ended, 2 dropped).
  void forge(std::uint8_t status) {
    mitl_wire::Observation o;
    o.robot(0);  // R1 in the roster R1,R2
    o.tick(0);
    o.cell(mitl_wire::WireCell{});
    o.status(status);
    o.run_id(tag_);
    (void)writer_->write(&o);
  }

 private:
  std::uint64_t tag_;
  std::unique_ptr<ParticipantFactory> factory_;
  ParticipantPtr participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

TEST_F(DdsBusTest, AnAgentToldTheSecretFollowsNoWorldThatCannotProveIt) {
  const std::filesystem::path r1_log =
      std::filesystem::path(::testing::TempDir()) / ("dds_bus_impostor_" + std::to_string(::getpid()) + ".log");
  Child r1(agent_args("R1"), r1_log);
  Child r2(agent_args("R2"));
  // Before any world exists, the impostor's observations are the first R1 hears: forged
  // tick-0 observations and a forged "the run ended", over and over.
  Impostor impostor(domain_, secret_);
  for (int i = 0; i < 40; ++i) {
    impostor.forge(i % 2 == 0 ? 0 : 1);
    std::this_thread::sleep_for(25ms);
  }
  ASSERT_FALSE(r1.wait(0ms).has_value()) << "R1 ended on the impostor's word";
  // The real world still gets R1: it answers every round, and the run ends normally.
  DdsBus bus(options());
  ASSERT_TRUE(bus.wait_for_agents(15s).empty()) << "agents did not come up";
  for (Tick t = 0; t < 10; ++t) {
    impostor.forge(0);
    ASSERT_EQ(bus.round(t, observations(t)).size(), 2u) << "tick " << t;
  }
  EXPECT_TRUE(bus.dropped().empty());
  bus.finish(10);
  EXPECT_EQ(exit_code(r1.wait(5s)), 0);
  EXPECT_EQ(exit_code(r2.wait(5s)), 0);
  const std::string log = mitl::testing::slurp(r1_log);
  EXPECT_NE(log.find("does not prove it is this run's world"), std::string::npos) << log.substr(0, 2000);
  std::filesystem::remove(r1_log);
}

TEST_F(DdsBusTest, AgentsLeaveWhenTheWorldDisappears) {
  Child r1(agent_args("R1"));
  Child r2(agent_args("R2"));
  {
    DdsBus bus(options());
    ASSERT_TRUE(bus.wait_for_agents(15s).empty());
    ASSERT_EQ(bus.round(0, observations(0)).size(), 2u);
  }  // destroyed without finish(): the agents see the world's writer go away
  EXPECT_EQ(exit_code(r1.wait(5s)), 4);
  EXPECT_EQ(exit_code(r2.wait(5s)), 4);
}

TEST_F(DdsBusTest, AgentGivesUpWithoutAWorld) {
  Child r1(agent_args("R1", "", 1000));
  EXPECT_EQ(exit_code(r1.wait(5s)), 5);
}

}  // namespace
}  // namespace mitl::transport
