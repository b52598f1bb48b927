// libFuzzer target: parse_campaign must turn any byte string into a Campaign or a Diagnostic,
// never crash, hang or leak. Every diagnostic must point at a line of the input; a campaign that
// parses must expand to its matrix with unique run ids and command lines for every run.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string_view>

#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/planning_study.hpp"
#include "mitl/experiment/run_matrix.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const mitl::Result<mitl::Campaign> r = mitl::parse_campaign(text, "fuzz.yaml");
  if (!r.ok()) {
    if (r.error().line <= 0 || r.error().message.empty()) std::abort();
    (void)r.error().format();
    return 0;
  }
  const mitl::Campaign& c = r.value();
  if (c.planning) {
    // Mode planning has generated instances instead (planning_study.hpp): unique ids too.
    const std::size_t n = c.planning->robots.size() * c.planning->region_sizes.size() *
                          static_cast<std::size_t>(c.planning->instances);
    if (n == 0 || !c.scenarios.empty() || !c.seeds.empty()) std::abort();
    if (n > 2000) return 0;
    std::set<std::string> ids;
    for (const mitl::PlanningRun& run : mitl::expand_planning(c))
      if (!ids.insert(run.run.id).second || mitl::planning_run_arguments(c, run, "out").size() != 11) std::abort();
    if (ids.size() != n) std::abort();
    return 0;
  }
  if (c.scenarios.empty() || c.seeds.empty() || c.transports.empty() || c.exchanges.empty() || c.lookaheads.empty())
    std::abort();
  // Expanding a huge (but legal) matrix is slow, not wrong: keep the fuzzer fast.
  std::size_t runs = c.scenarios.size() * c.transports.size() * c.exchanges.size() * c.lookaheads.size() * c.seeds.size();
  for (const auto& a : c.faults) runs *= a.values.size();
  if (runs > 2000) return 0;
  const std::vector<mitl::RunConfig> matrix = mitl::expand(c);
  if (matrix.size() != runs) std::abort();
  std::set<std::string> ids;
  for (const mitl::RunConfig& run : matrix) {
    if (!ids.insert(run.id).second) std::abort();
    if (mitl::run_arguments(c, run, "out").size() < 4) std::abort();
  }
  return 0;
}
