// Completeness of the decentralized method against the centralized baseline on tight random
// instances (short windows, little slack: tests/support/soundness_scenario.hpp with
// tight = true). For 2, 3 and 4 heavy robots it prints how often the centralized planner finds
// a joint run, how often the decentralized run satisfies every mission, and how often the
// decentralized run is sound but incomplete (a joint run exists, yet some mission fails
// because a request was refused or came too late). A decentralized success the centralized
// planner calls infeasible would contradict the baseline's completeness: it is counted and
// makes the program exit 1.
//
// The first table is the single agile robot with the default exchange (paper), as always. The
// second runs the same instances (the heavy robots, their missions and R0 do not depend on the
// agile options: the other agile robots are drawn last) under each exchange configuration: one
// agile robot with exchange paper, eager and direct, and 2 and 3 agile robots with strategy
// partition and staggered (exchange paper). Per configuration and size: the share of instances
// where every mission holds with its 95% Wilson interval, next to the centralized planner's
// share of instances it solves, and the share that holds among the instances the centralized
// planner solved (the completeness relative to the baseline).
//
// Usage: completeness_bench [INSTANCES_PER_SIZE=60] [CENTRAL_DEADLINE_S=2]
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../tests/support/soundness_scenario.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/experiment/experiment_stats.hpp"
#include "mitl/planning/central.hpp"
#include "mitl/planning/central_scenario.hpp"
#include "mitl/world/lockstep.hpp"

namespace {

/// One exchange configuration of the second table.
struct Config {
  std::string exchange;  // "" : the scenario default (paper)
  int agiles = 1;
  std::string strategy;  // "" : not written (one agile robot)
  [[nodiscard]] std::string label() const {
    return (exchange.empty() ? std::string("paper") : exchange) + " | " + std::to_string(agiles) + " | " +
           (strategy.empty() ? std::string("-") : strategy);
  }
};

/// Counts of one configuration at one size.
struct Tally {
  int instances = 0, held = 0, held_where_found = 0, incomplete = 0, contradictions = 0;
};

std::string share(int x, int n) {
  std::ostringstream s;
  const mitl::ConfidenceInterval ci = mitl::wilson_interval(static_cast<std::size_t>(x), static_cast<std::size_t>(n));
  s << x << "/" << n << " (" << std::fixed << std::setprecision(0) << (n > 0 ? 100.0 * x / n : 0.0) << " %, ["
    << 100.0 * ci.lo << ", " << 100.0 * ci.hi << "])";
  return s.str();
}

/// Runs the decentralized method on `yaml`; true when every mission holds. nullopt when the
/// loader refuses the scenario (reported on stderr).
std::optional<bool> decentral_holds(const std::string& yaml, std::uint64_t seed, const std::string& what) {
  auto sc = mitl::load_scenario(yaml, "tight.yaml");
  if (!sc) {
    std::cerr << "seed " << seed << " (" << what << "): " << sc.error().format() << "\n";
    return std::nullopt;
  }
  mitl::World world(sc.value());
  mitl::InMemoryBus bus = mitl::in_memory_bus_for(sc.value());
  mitl::run_world(world, bus);
  bool all = true;
  for (const auto& [r, v] : world.recording().verdict) all = all && v.satisfied;
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  const int per_size = argc > 1 ? std::max(1, std::atoi(argv[1])) : 60;
  const double deadline = argc > 2 ? std::atof(argv[2]) : 2.0;
  const std::vector<Config> configs = {{"paper", 1, ""},          {"eager", 1, ""},           {"direct", 1, ""},
                                       {"", 2, "partition"},      {"", 2, "staggered"},       {"", 3, "partition"},
                                       {"", 3, "staggered"}};
  int contradictions = 0;
  // [size index][config index]
  std::vector<std::vector<Tally>> tallies(3, std::vector<Tally>(configs.size()));
  std::vector<int> central_found(3, 0), central_unknown(3, 0);
  std::cout << "robots | instances | centralized found | decentralized all hold | sound but incomplete | "
               "centralized out of budget\n";
  std::cout << "---|---|---|---|---|---\n";
  for (int n = 2; n <= 4; ++n) {
    const auto si = static_cast<std::size_t>(n - 2);
    int found = 0, decentral = 0, incomplete = 0, unknown = 0;
    mitl::testing::SoundnessOptions opt;
    opt.min_heavy = opt.max_heavy = n;
    opt.tight = true;
    opt.p_many_f = 0;
    for (int k = 0; k < per_size; ++k) {
      const auto seed = static_cast<std::uint64_t>(1000003) * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(k);
      const std::string yaml = mitl::testing::soundness_scenario_yaml(seed, opt);
      auto sc = mitl::load_scenario(yaml, "tight.yaml");
      if (!sc) {
        std::cerr << "seed " << seed << ": " << sc.error().format() << "\n";
        return 2;
      }
      const std::optional<bool> base = decentral_holds(yaml, seed, "default");
      if (!base) return 2;
      const bool all = *base;
      auto setup = mitl::central_setup(sc.value());
      if (!setup) return 2;
      mitl::CentralOptions copt;
      copt.deadline_s = deadline;
      const mitl::CentralResult c = mitl::synthesize_central(setup->problem, copt);
      const bool c_found = c.status == mitl::CentralStatus::Found;
      const bool c_unknown = c.status == mitl::CentralStatus::TimedOut || c.status == mitl::CentralStatus::OutOfMemory;
      const bool c_infeasible = c.status == mitl::CentralStatus::Infeasible;
      found += c_found;
      unknown += c_unknown;
      decentral += all;
      incomplete += c_found && !all;
      if (all && c_infeasible) {
        ++contradictions;
        std::cerr << "seed " << seed << ": decentralized run satisfies every mission, centralized says infeasible\n";
      }
      for (std::size_t ci = 0; ci < configs.size(); ++ci) {
        const Config& cf = configs[ci];
        mitl::testing::SoundnessOptions o = opt;
        o.agiles = cf.agiles;
        o.strategy = cf.strategy;
        o.exchange = cf.exchange;
        const std::optional<bool> held = decentral_holds(mitl::testing::soundness_scenario_yaml(seed, o), seed, cf.label());
        if (!held) return 2;
        Tally& t = tallies[si][ci];
        ++t.instances;
        t.held += *held;
        t.held_where_found += c_found && *held;
        t.incomplete += c_found && !*held;
        if (*held && c_infeasible) {
          ++t.contradictions;
          ++contradictions;
          std::cerr << "seed " << seed << " (" << cf.label()
                    << "): decentralized run satisfies every mission, centralized says infeasible\n";
        }
      }
    }
    central_found[si] = found;
    central_unknown[si] = unknown;
    auto pct = [&](int x) {
      std::ostringstream s;
      s << x << " (" << std::fixed << std::setprecision(0) << 100.0 * x / per_size << " %)";
      return s.str();
    };
    std::cout << n << " | " << per_size << " | " << pct(found) << " | " << pct(decentral) << " | " << pct(incomplete)
              << " | " << pct(unknown) << "\n";
  }

  std::cout << "\nrobots | exchange | agile | strategy | instances | every mission holds (95% Wilson) | "
               "centralized found (95% Wilson) | holds where centralized found (95% Wilson) | sound but incomplete | "
               "contradictions\n";
  std::cout << "---|---|---|---|---|---|---|---|---|---\n";
  auto row = [&](const std::string& robots, const Config& cf, const Tally& t, int found) {
    std::cout << robots << " | " << cf.label() << " | " << t.instances << " | " << share(t.held, t.instances) << " | "
              << share(found, t.instances) << " | " << share(t.held_where_found, found) << " | " << t.incomplete
              << " | " << t.contradictions << "\n";
  };
  for (int n = 2; n <= 4; ++n)
    for (std::size_t ci = 0; ci < configs.size(); ++ci)
      row(std::to_string(n), configs[ci], tallies[static_cast<std::size_t>(n - 2)][ci],
          central_found[static_cast<std::size_t>(n - 2)]);
  for (std::size_t ci = 0; ci < configs.size(); ++ci) {
    Tally all;
    int found = 0;
    for (std::size_t si = 0; si < 3; ++si) {
      const Tally& t = tallies[si][ci];
      all.instances += t.instances;
      all.held += t.held;
      all.held_where_found += t.held_where_found;
      all.incomplete += t.incomplete;
      all.contradictions += t.contradictions;
      found += central_found[si];
    }
    row("2-4", configs[ci], all, found);
  }
  int unknown_total = 0;
  for (int u : central_unknown) unknown_total += u;
  std::cout << "\ncentralized deadline " << deadline << " s; out of budget (counted as not found): " << unknown_total
            << " of " << 3 * per_size << " instances\n";
  return contradictions == 0 ? 0 : 1;
}
