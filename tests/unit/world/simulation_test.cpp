// The whole method in one process: the paper's case study, determinism, and Theorem IV-1 on
// random scenarios — every verdict comes from the monitor on the recorded run.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <vector>

#include "support/random_scenario.hpp"
#include "mitl/planning/central_scenario.hpp"
#include "mitl/exchange/decompose.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/trace/trace.hpp"

namespace mitl {
namespace {

const std::string kRoot = MITL_SOURCE_DIR;

Scenario load(const std::string& rel) {
  auto sc = load_scenario_file(kRoot + "/" + rel);
  EXPECT_TRUE(sc.ok()) << (sc.ok() ? "" : sc.error().format());
  return sc.value();
}

struct SimRun {
  Recording rec;
  std::string trace;
};

SimRun simulate(const Scenario& sc, WorldFaults faults = {}) {
  World world(sc, faults);
  InMemoryBus bus = in_memory_bus_for(sc);
  run_world(world, bus);
  return {world.recording(), write_trace(sc, world.recording(), RunInfo{R"({"transport":"in-memory"})"})};
}

bool all_hold(const Recording& rec) {
  for (const auto& [r, v] : rec.verdict)
    if (!v.satisfied) return false;
  return !rec.verdict.empty();
}

/// Answers every robot's observation with a decision to stay where it is; counts rounds.
class StayBus final : public AgentBus {
 public:
  std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) override {
    ticks.push_back(tick);
    std::map<std::string, Decision> out;
    for (const auto& [name, o] : observations) {
      Decision d;
      d.tick = tick;
      d.next = o.cell;
      out.emplace(name, d);
    }
    return out;
  }
  void finish(Tick) override {}
  std::vector<Tick> ticks;
};

TEST(AgentBusDrive, DefaultRunsRoundsInOrderUntilAdvanceSaysStop) {
  StayBus bus;
  Observation o;
  o.cell = {1, 2};
  std::vector<std::size_t> seen;
  bus.drive(AgentBus::Round{0, {{"R1", o}}}, [&](const std::map<std::string, Decision>& decisions) {
    seen.push_back(decisions.size());
    EXPECT_EQ(decisions.at("R1").next, (Cell{1, 2}));
    const Tick next = bus.ticks.back() + 1;
    if (next == 4) return std::optional<AgentBus::Round>{};
    Observation n = o;
    n.tick = next;
    return std::optional<AgentBus::Round>(AgentBus::Round{next, {{"R1", n}}});
  });
  EXPECT_EQ(bus.ticks, (std::vector<Tick>{0, 1, 2, 3}));
  EXPECT_EQ(seen, (std::vector<std::size_t>{1, 1, 1, 1}));
  EXPECT_THROW(bus.drive(AgentBus::Round{}, [](const auto&) -> std::optional<AgentBus::Round> {
                 throw std::runtime_error("world failed");
               }),
               std::runtime_error);
}

TEST(Simulation, PaperCaseStudyAllMissionsHold) {
  for (ExchangeMode mode : {ExchangeMode::Paper, ExchangeMode::Eager}) {
    const Scenario sc = with_exchange(load("deploy/scenarios/paper_case_study.yaml"), mode);
    const SimRun run = simulate(sc);
    ASSERT_EQ(run.rec.verdict.size(), 4u);
    for (const auto& [robot, v] : run.rec.verdict) EXPECT_TRUE(v.satisfied) << robot;
    EXPECT_TRUE(check_trace(run.trace).problems.empty()) << check_trace(run.trace).problems.front();
    // Every request of Table I was delivered and accepted.
    int accepted = 0;
    for (const auto& e : run.rec.events)
      if (e.type == mitl::EventKind::Replan && e.ok) accepted += static_cast<int>(e.requests.size());
    EXPECT_EQ(accepted, 3);
  }
}

TEST(Simulation, SameScenarioSameTrace) {
  const Scenario sc = load("deploy/scenarios/paper_case_study.yaml");
  EXPECT_EQ(simulate(sc).trace, simulate(sc).trace);
  WorldFaults lossy{0.3, 7, {}};
  EXPECT_EQ(simulate(sc, lossy).trace, simulate(sc, lossy).trace);
}

TEST(Simulation, LossyRadioStillCompletesWithoutDoubleApplication) {
  const Scenario sc = load("deploy/scenarios/paper_case_study.yaml");
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const SimRun run = simulate(sc, WorldFaults{0.3, seed, {}});
    EXPECT_TRUE(all_hold(run.rec)) << "seed " << seed;
    std::map<std::string, int> replans;
    for (const auto& e : run.rec.events)
      if (e.type == mitl::EventKind::Replan) ++replans[e.robot];
    for (const auto& [r, n] : replans) EXPECT_EQ(n, 1) << r << " applied a delivery twice (seed " << seed << ")";
  }
}

// Requests the decomposition produces, in total (what must be accepted for Theorem IV-1).
int requests_expected(const Scenario& sc, bool& solvable) {
  int n = 0;
  solvable = true;
  for (const RobotSpec& r : sc.robots) {
    if (r.mission.empty()) continue;
    auto m = analyze_mission(sc, r.name, r.mission);
    EXPECT_TRUE(m.ok());
    auto d = decompose(sc, m.value());
    if (!d) {
      solvable = false;
      continue;
    }
    n += static_cast<int>(d->requests.size());
  }
  return n;
}

int requests_accepted(const Recording& rec) {
  std::set<std::pair<std::string, std::uint32_t>> seen;
  int n = 0;
  for (const auto& e : rec.events)
    if (e.type == mitl::EventKind::Ack && e.to == "R0" && seen.insert({e.from, e.seq}).second)
      for (bool a : e.accepted) n += a ? 1 : 0;
  return n;
}

TEST(Simulation, TheoremIV1OnRandomScenarios) {
  int runs = 0, all_accepted = 0, held = 0;
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    auto sc = load_scenario(testing::random_scenario_yaml(seed), "random.yaml");
    ASSERT_TRUE(sc.ok()) << sc.error().format() << "\n" << testing::random_scenario_yaml(seed);
    bool solvable = true;
    const int expected = requests_expected(sc.value(), solvable);
    const SimRun run = simulate(sc.value());
    const auto problems = check_trace(run.trace).problems;
    ASSERT_TRUE(problems.empty()) << "seed " << seed << ": " << problems.front();
    ++runs;
    if (solvable && requests_accepted(run.rec) == expected) {
      ++all_accepted;
      EXPECT_TRUE(all_hold(run.rec)) << "seed " << seed << ": every request accepted but a mission fails";
    }
    held += all_hold(run.rec) ? 1 : 0;
  }
  std::cout << "[ stats    ] " << runs << " random scenarios: every request accepted in " << all_accepted
            << ", every mission held in " << held << "\n";
  EXPECT_GT(all_accepted, runs / 4);  // the generator must exercise the theorem, not only rejections
}

TEST(Simulation, DecentralizedVersusCentralizedOnSmallInstances) {
  testing::RandomScenarioOptions o;
  o.min_heavy = o.max_heavy = 2;
  o.min_side = 3;
  o.max_side = 4;
  o.obstacles = 0.0;
  int central_found = 0, both = 0, decentral_only = 0, undecided = 0;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    auto sc = load_scenario(testing::random_scenario_yaml(1000 + seed, o), "small.yaml");
    ASSERT_TRUE(sc.ok()) << sc.error().format();
    const SimRun run = simulate(sc.value());
    auto setup = central_setup(sc.value());
    ASSERT_TRUE(setup.ok());
    CentralOptions opt;
    opt.deadline_s = 5;
    const CentralResult c = synthesize_central(setup->problem, opt);
    const bool d_ok = all_hold(run.rec);
    if (c.status == CentralStatus::Found) {
      ++central_found;
      both += d_ok ? 1 : 0;
    } else if (c.status == CentralStatus::Infeasible) {
      // The decentralized run is a joint run too: it cannot satisfy an infeasible conjunction.
      EXPECT_FALSE(d_ok) << "seed " << seed;
      decentral_only += d_ok ? 1 : 0;
    } else {
      ++undecided;
    }
  }
  std::cout << "[ stats    ] centralized found " << central_found << " of 25; decentralized also succeeded in "
            << both << "; centralized out of budget in " << undecided << "\n";
  EXPECT_EQ(decentral_only, 0);
}

}  // namespace
}  // namespace mitl
