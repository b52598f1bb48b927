// Synthesis time of synthesize() on feasible missions: 64x64 grids with ~10% obstacles and
// 4/8/12 terms, and a 10x10 region (the paper's setting) with 2-4 terms. Terms are read off a
// random waypoint walk, so every instance is satisfiable by construction.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "mitl/model/grid.hpp"
#include "mitl/model/region.hpp"
#include "mitl/planning/synth.hpp"
#include "mitl/model/wts.hpp"

namespace {

using mitl::StateId;
using mitl::Tick;

constexpr int kStepTicks = 11;
constexpr int kInstances = 16;

/// A grid with ~10% obstacles; the WTS is restricted to `region` when given.
struct World {
  std::unique_ptr<mitl::Grid> grid;
  std::unique_ptr<mitl::Wts> wts;
};

World make_world(int side, std::uint64_t seed, const mitl::Region* region) {
  std::mt19937_64 rng(seed);
  std::vector<bool> blocked(static_cast<std::size_t>(side * side));
  for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = std::bernoulli_distribution(0.1)(rng);
  World w;
  w.grid = std::make_unique<mitl::Grid>(side, side, std::move(blocked));
  if (region) {
    const std::vector<bool> mask = region->mask(*w.grid);
    w.wts = std::make_unique<mitl::Wts>(mitl::Wts::from_grid(*w.grid, kStepTicks, &mask));
  } else {
    w.wts = std::make_unique<mitl::Wts>(mitl::Wts::from_grid(*w.grid, kStepTicks));
  }
  return w;
}

/// BFS predecessor tree from `source` (unit-step grid WTS).
std::vector<StateId> bfs_tree(const mitl::Wts& wts, StateId source) {
  std::vector<StateId> pred(static_cast<std::size_t>(wts.size()), -2);
  std::vector<StateId> queue{source};
  pred[static_cast<std::size_t>(source)] = -1;
  for (std::size_t head = 0; head < queue.size(); ++head)
    for (const mitl::Transition& tr : wts.out(queue[head]))
      if (pred[static_cast<std::size_t>(tr.to)] == -2) {
        pred[static_cast<std::size_t>(tr.to)] = queue[head];
        queue.push_back(tr.to);
      }
  return pred;
}

/// A mission of `terms` terms satisfied by a random waypoint walk (one state per epoch).
mitl::SynthesisProblem make_problem(const mitl::Wts& wts, int terms, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  StateId here = pick(0, wts.size() - 1);
  const std::vector<StateId> reach = bfs_tree(wts, here);
  std::vector<StateId> walk{here};
  for (int leg = 0; leg < terms; ++leg) {
    StateId target = pick(0, wts.size() - 1);
    while (reach[static_cast<std::size_t>(target)] == -2) target = pick(0, wts.size() - 1);
    const std::vector<StateId> pred = bfs_tree(wts, target);  // walk here -> target
    for (StateId s = here; s != target;) walk.push_back(s = pred[static_cast<std::size_t>(s)]);
    for (int idle = pick(0, 4); idle > 0; --idle) walk.push_back(target);
    here = target;
  }
  mitl::SynthesisProblem p;
  p.wts = &wts;
  p.start = walk.front();
  const int epochs = static_cast<int>(walk.size());
  for (int k = 0; k < terms; ++k) {
    const int e = pick(0, epochs - 1);
    const StateId s = walk[static_cast<std::size_t>(e)];
    if (k % 4 == 3) {  // G over the ticks the walk stays on s
      int last = e;
      while (last + 1 < epochs && walk[static_cast<std::size_t>(last + 1)] == s) ++last;
      p.terms.push_back({mitl::TermKind::Always, s, Tick{e} * kStepTicks, Tick{last + 1} * kStepTicks - 1});
    } else {
      const Tick lo = std::max(0, e - pick(0, 20)) * Tick{kStepTicks};
      const Tick hi = (e + pick(0, 20)) * Tick{kStepTicks} + pick(0, kStepTicks - 1);
      p.terms.push_back({mitl::TermKind::Eventually, s, lo, hi});
    }
  }
  return p;
}

void run(benchmark::State& state, const World& world) {
  const int terms = static_cast<int>(state.range(0));
  std::vector<mitl::SynthesisProblem> problems;
  for (int i = 0; i < kInstances; ++i)
    problems.push_back(make_problem(*world.wts, terms, 1000U + static_cast<unsigned>(i)));
  std::size_t next = 0;
  std::int64_t feasible = 0;
  for (auto _ : state) {
    auto result = mitl::synthesize(problems[next]);
    feasible += result.ok() ? 1 : 0;
    benchmark::DoNotOptimize(result);
    next = (next + 1) % problems.size();
  }
  if (feasible != static_cast<std::int64_t>(state.iterations())) state.SkipWithError("an instance was infeasible");
  state.counters["states"] = world.wts->size();
}

void BM_Synth_Grid64(benchmark::State& state) {
  static const World world = make_world(64, 7, nullptr);
  run(state, world);
}
BENCHMARK(BM_Synth_Grid64)->Arg(4)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_Synth_Region10(benchmark::State& state) {
  static const mitl::Region region{"W1", 20, 29, 30, 39};
  static const World world = make_world(64, 7, &region);
  run(state, world);
}
BENCHMARK(BM_Synth_Region10)->Arg(2)->Arg(3)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
