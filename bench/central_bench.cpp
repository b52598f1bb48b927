// Centralized baseline (central.hpp) on the paper's comparison sizes: 2 robots with side-by-side
// regions, and 4 robots with regions in a 2x2 arrangement (W1 top-left, W2 top-right, W3
// bottom-right, W4 bottom-left, as in case study 1), region sizes rows x cols from 3x2 to 10x10,
// no obstacles, one step = one tick.
//
// Mission (feasible by construction): each robot Ri starts in the outer corner of its region Wi
// and has two own terms in Wi, with D = r+c-2 the region's diameter and s = D/2 a slack that
// lets robots wander (without slack the window pruning leaves almost nothing to search):
//   G[r+s, r+s+1] Ri@g_i          (g_i: the corner r-1 rows "down" from the start)
//   F[r+D+2s, r+D+3s+2] Ri@f_i    (f_i: the corner c-1 cols "across" from the start)
// and R1, R2 share one meet term F[2r+D+3s+1, 2r+D+4s+4] (R1@m & R2@m), m the W1 corner next
// to W2 (r-1 moves from f_1, r moves from f_2).
// "Down" and "across" are mirrored per region so every robot has the same distances. The meeting
// robots R1 and R2 plan over W1 u W2 (the meet needs R2 inside W1); every other robot is confined
// to its own region. Time, states explored and the outcome are reported; TimedOut/OutOfMemory
// show up as counters (timed_out, out_of_memory), never as benchmark errors.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "mitl/planning/central.hpp"
#include "mitl/model/grid.hpp"
#include "mitl/model/wts.hpp"

namespace {

using mitl::Cell;
using mitl::JointTerm;
using mitl::TermKind;

/// The instance with its Wts kept alive next to the problem that points at them.
struct Instance {
  mitl::Grid grid;
  std::vector<mitl::Wts> wts;
  mitl::CentralProblem problem;
};

/// Global cell of region `k`'s local (lr, lc), mirrored so local (0,0) is the outer corner.
Cell place(int k, int r, int c, int lr, int lc) {
  const bool right = k == 1 || k == 2;
  const bool bottom = k == 2 || k == 3;
  const int row = bottom ? 2 * r - 1 - lr : lr;
  const int col = right ? 2 * c - 1 - lc : lc;
  return {row, col};
}

Instance make_instance(int robots, int r, int c) {
  const int grid_rows = robots == 2 ? r : 2 * r;
  Instance in{mitl::Grid(grid_rows, 2 * c, std::vector<bool>(static_cast<std::size_t>(grid_rows * 2 * c), false)),
              {}, {}};
  const mitl::Grid& g = in.grid;
  auto region_of = [&](Cell x) {
    const bool right = x.col >= c;
    const bool bottom = x.row >= r;
    return bottom ? (right ? 2 : 3) : (right ? 1 : 0);
  };
  in.wts.reserve(static_cast<std::size_t>(robots));  // the problem points into this vector
  for (int k = 0; k < robots; ++k) {
    std::vector<bool> mask(static_cast<std::size_t>(g.size()), false);
    for (int i = 0; i < g.size(); ++i) {
      const int reg = region_of(g.cell(i));
      mask[static_cast<std::size_t>(i)] = reg == k || (k < 2 && reg < 2);
    }
    in.wts.push_back(mitl::Wts::from_grid(g, 1, &mask));
  }
  const int d = r + c - 2;
  const int s = d / 2;
  auto state = [&](int k, Cell x) { return *in.wts[static_cast<std::size_t>(k)].find(x); };
  mitl::CentralProblem& p = in.problem;
  for (int k = 0; k < robots; ++k) {
    p.robots.push_back({"R" + std::to_string(k + 1), &in.wts[static_cast<std::size_t>(k)], state(k, place(k, r, c, 0, 0))});
    p.terms.push_back(JointTerm{TermKind::Always, r + s, r + s + 1, {{k, state(k, place(k, r, c, r - 1, 0))}}});
    p.terms.push_back(JointTerm{TermKind::Eventually, r + d + 2 * s, r + d + 3 * s + 2, {{k, state(k, place(k, r, c, 0, c - 1))}}});
  }
  const Cell meet = place(0, r, c, r - 1, c - 1);
  p.terms.push_back(JointTerm{TermKind::Eventually, 2 * r + d + 3 * s + 1, 2 * r + d + 4 * s + 4, {{0, state(0, meet)}, {1, state(1, meet)}}});
  return in;
}

void bm_central(benchmark::State& st, int robots, int r, int c) {
  const Instance in = make_instance(robots, r, c);
  // About 16 bytes per stored state plus the hash table of the widest layer: 400M states stay
  // well inside 24 GB.
  mitl::CentralOptions options;
  options.deadline_s = 60.0;
  options.max_states = 400'000'000;
  mitl::CentralResult res;
  for (auto _ : st) {
    res = mitl::synthesize_central(in.problem, options);
    benchmark::DoNotOptimize(res.states_explored);
  }
  st.counters["states"] = static_cast<double>(res.states_explored);
  st.counters["synth_ms"] = res.synthesis_us / 1000.0;
  st.counters["found"] = res.status == mitl::CentralStatus::Found;
  st.counters["infeasible"] = res.status == mitl::CentralStatus::Infeasible;
  st.counters["timed_out"] = res.status == mitl::CentralStatus::TimedOut;
  st.counters["out_of_memory"] = res.status == mitl::CentralStatus::OutOfMemory;
  st.SetLabel(mitl::to_string(res.status));
}

/// Registers one size; instances that take more than a fraction of a second run once.
void add(int robots, int r, int c, bool big) {
  const std::string name = "central/" + std::to_string(robots) + "robots/" + std::to_string(r) + "x" + std::to_string(c);
  auto* b = benchmark::RegisterBenchmark(name.c_str(), bm_central, robots, r, c);
  b->Unit(benchmark::kMillisecond);
  if (big) b->Iterations(1);
}

const int kRegistered = [] {
  const int sizes[][2] = {{3, 2}, {3, 3}, {4, 3}, {4, 4}, {5, 5}, {10, 10}};
  for (const auto& s : sizes) add(2, s[0], s[1], s[0] >= 10);
  for (const auto& s : sizes) add(4, s[0], s[1], s[0] >= 4);
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
