// Completeness of the decentralized method against the centralized baseline on tight random
// instances (short windows, little slack: tests/support/soundness_scenario.hpp with
// tight = true). For 2, 3 and 4 heavy robots it prints how often the centralized planner finds
// a joint run, how often the decentralized run satisfies every mission, and how often the
// decentralized run is sound but incomplete (a joint run exists, yet some mission fails
// because a request was refused or came too late). A decentralized success the centralized
// planner calls infeasible would contradict the baseline's completeness: it is counted and
// makes the program exit 1.
//
// Usage: completeness_bench [INSTANCES_PER_SIZE=60] [CENTRAL_DEADLINE_S=2]
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <string>

#include "../tests/support/soundness_scenario.hpp"
#include "mitl/planning/central.hpp"
#include "mitl/planning/central_scenario.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/world/lockstep.hpp"

int main(int argc, char** argv) {
  const int per_size = argc > 1 ? std::max(1, std::atoi(argv[1])) : 60;
  const double deadline = argc > 2 ? std::atof(argv[2]) : 2.0;
  int contradictions = 0;
  std::cout << "robots | instances | centralized found | decentralized all hold | sound but incomplete | "
               "centralized out of budget\n";
  std::cout << "---|---|---|---|---|---\n";
  for (int n = 2; n <= 4; ++n) {
    int found = 0, decentral = 0, incomplete = 0, unknown = 0;
    mitl::testing::SoundnessOptions opt;
    opt.min_heavy = opt.max_heavy = n;
    opt.tight = true;
    opt.p_many_f = 0;
    for (int k = 0; k < per_size; ++k) {
      const auto seed = static_cast<std::uint64_t>(1000003) * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(k);
      auto sc = mitl::load_scenario(mitl::testing::soundness_scenario_yaml(seed, opt), "tight.yaml");
      if (!sc) {
        std::cerr << "seed " << seed << ": " << sc.error().format() << "\n";
        return 2;
      }
      mitl::World world(sc.value());
      mitl::InMemoryBus bus = mitl::in_memory_bus_for(sc.value());
      mitl::run_world(world, bus);
      bool all = true;
      for (const auto& [r, v] : world.recording().verdict) all = all && v.satisfied;
      auto setup = mitl::central_setup(sc.value());
      if (!setup) return 2;
      mitl::CentralOptions copt;
      copt.deadline_s = deadline;
      const mitl::CentralResult c = mitl::synthesize_central(setup->problem, copt);
      const bool c_found = c.status == mitl::CentralStatus::Found;
      const bool c_unknown = c.status == mitl::CentralStatus::TimedOut || c.status == mitl::CentralStatus::OutOfMemory;
      found += c_found;
      unknown += c_unknown;
      decentral += all;
      incomplete += c_found && !all;
      if (all && c.status == mitl::CentralStatus::Infeasible) {
        ++contradictions;
        std::cerr << "seed " << seed << ": decentralized run satisfies every mission, centralized says infeasible\n";
      }
    }
    auto pct = [&](int x) {
      std::ostringstream s;
      s << x << " (" << std::fixed << std::setprecision(0) << 100.0 * x / per_size << " %)";
      return s.str();
    };
    std::cout << n << " | " << per_size << " | " << pct(found) << " | " << pct(decentral) << " | " << pct(incomplete)
              << " | " << pct(unknown) << "\n";
  }
  return contradictions == 0 ? 0 : 1;
}
