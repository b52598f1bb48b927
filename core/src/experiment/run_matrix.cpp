#include "mitl/experiment/run_matrix.hpp"

#include <algorithm>
#include <cstdio>

namespace mitl {
namespace {

// Characters of an id: letters, digits, '.', '_', '-', '@', '+', '='; anything else becomes '_'.
std::string safe(std::string_view s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
                    c == '-' || c == '@' || c == '+' || c == '=';
    out += ok ? c : '_';
  }
  return out;
}

std::string hex8(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(h & 0xffffffffu));
  return buf;
}

void finish(const Campaign& c, RunConfig& r) {
  const CampaignScenario& s = c.scenarios[r.scenario];
  std::string key = "scenario=" + s.written + ";mode=" + to_string(c.mode) + ";transport=" + r.transport +
                    ";exchange=" + r.exchange + ";lookahead=" + r.lookahead;
  // Only with the key: the ids of campaigns written before it existed stay what they were.
  if (!r.agile_strategy.empty()) key += ";agile_strategy=" + r.agile_strategy;
  std::string readable = s.label;
  if (c.mode == RunMode::Launch) readable += "-" + r.transport;
  readable += "-" + (r.exchange.empty() ? std::string("default") : r.exchange);
  if (!r.agile_strategy.empty()) readable += "-" + r.agile_strategy;
  if (r.lookahead != "on") readable += "-lookahead" + r.lookahead;
  if (!r.arrivals.empty()) {
    key += ";arrivals=" + r.arrivals;
    if (r.arrivals != "0") readable += "-arrivals" + r.arrivals;
  }
  // Fault kinds in their canonical order, so that reordering the campaign's keys keeps the ids.
  for (const FaultKindInfo& k : fault_kinds())
    for (std::size_t a = 0; a < c.faults.size(); ++a) {
      if (c.faults[a].kind != k.kind) continue;
      const std::string v = r.faults[a].text();
      key += ";" + std::string(k.name) + "=" + v;
      if (v != "none" && !(k.kind == FaultKind::Loss && v == "0")) readable += "-" + std::string(k.name) + v;
    }
  r.cell_key = key;
  r.config_key = key + ";seed=" + std::to_string(r.seed);
  readable += "-s" + std::to_string(r.seed);
  if (readable.size() > 96) readable.resize(96);
  r.id = safe(readable) + "-" + hex8(fnv1a64(r.config_key));
}

}  // namespace

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return h;
}

std::vector<FaultSpec> RunConfig::all_faults() const {
  std::vector<FaultSpec> out;
  for (const FaultValue& v : faults) out.insert(out.end(), v.faults.begin(), v.faults.end());
  return out;
}

std::vector<RunConfig> expand(const Campaign& c) {
  std::vector<RunConfig> out;
  // Odometer over the fault axes: the last axis turns fastest.
  std::vector<std::size_t> pick(c.faults.size(), 0);
  auto next_pick = [&] {
    for (std::size_t a = c.faults.size(); a-- > 0;) {
      if (++pick[a] < c.faults[a].values.size()) return true;
      pick[a] = 0;
    }
    return false;
  };
  // A Campaign built in code may leave the strategies empty: that is the scenarios' own.
  const std::vector<std::string> strategies =
      c.agile_strategies.empty() ? std::vector<std::string>{""} : c.agile_strategies;
  const std::vector<std::string> arrivals_axis = c.arrivals.empty() ? std::vector<std::string>{""} : c.arrivals;
  for (std::size_t s = 0; s < c.scenarios.size(); ++s)
    for (const std::string& transport : c.transports)
      for (const std::string& exchange : c.exchanges)
        for (const std::string& strategy : strategies)
        for (const std::string& lookahead : c.lookaheads)
        for (const std::string& arrivals : arrivals_axis) {
          std::fill(pick.begin(), pick.end(), 0);
          do {
            for (std::uint64_t seed : c.seeds) {
              RunConfig r;
              r.index = out.size();
              r.scenario = s;
              r.transport = transport;
              r.exchange = exchange.empty() ? c.scenarios[s].exchange : exchange;
              r.agile_strategy = strategy;
              r.lookahead = lookahead;
              r.arrivals = arrivals;
              for (std::size_t a = 0; a < c.faults.size(); ++a) r.faults.push_back(c.faults[a].values[pick[a]]);
              r.seed = seed;
              finish(c, r);
              out.push_back(std::move(r));
            }
          } while (next_pick());
        }
  return out;
}

std::vector<std::string> run_arguments(const Campaign& c, const RunConfig& run, const std::string& out_dir) {
  const CampaignScenario& s = c.scenarios[run.scenario];
  std::vector<std::string> a = {to_string(c.mode), s.path, "--out", out_dir};
  if (!run.exchange.empty()) a.insert(a.end(), {"--exchange", run.exchange});
  if (!run.agile_strategy.empty()) a.insert(a.end(), {"--agile-strategy", run.agile_strategy});
  a.insert(a.end(), {"--lookahead", run.lookahead, "--seed", std::to_string(run.seed)});
  if (!run.arrivals.empty() && run.arrivals != "0") a.insert(a.end(), {"--arrivals", "poisson:" + run.arrivals});
  if (c.mode == RunMode::Sim) {
    for (const FaultSpec& f : run.all_faults())
      if (f.kind == FaultKind::Loss) a.insert(a.end(), {"--loss", f.text});
    return a;
  }
  a.insert(a.end(), {"--transport", run.transport});
  if (c.deadline_ms > 0) a.insert(a.end(), {"--deadline-ms", std::to_string(c.deadline_ms)});
  for (const FaultSpec& f : run.all_faults()) a.insert(a.end(), {"--fault", fault_argument(f)});
  return a;
}

}  // namespace mitl
