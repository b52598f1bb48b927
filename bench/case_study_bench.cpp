// The paper's case study: synthesis of each independent task (Table I) inside its region,
// Alg. 1 per robot, all planning of a run, and the whole single-process simulation.
#include <benchmark/benchmark.h>

#include "mitl/exchange/decompose.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/world/lockstep.hpp"

namespace {

const mitl::Scenario& paper() {
  static const mitl::Scenario sc = [] {
    auto r = mitl::load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml");
    if (!r) throw std::runtime_error(r.error().format());
    return r.value();
  }();
  return sc;
}

mitl::Mission mission(const std::string& robot) {
  return mitl::analyze_mission(paper(), robot, paper().robot(robot)->mission).value();
}

// Synthesis of the independent task ϕi of Table I in region Wi (what UPPAAL did in the paper).
void BM_CaseStudyIndependentTaskSynthesis(benchmark::State& state) {
  const std::string robot = "R" + std::to_string(state.range(0));
  const mitl::Scenario& sc = paper();
  const auto d = mitl::decompose(sc, mission(robot)).value();
  const mitl::RobotSpec& r = *sc.robot(robot);
  const auto mask = sc.region(r.region)->mask(sc.grid);
  const mitl::Wts wts = mitl::Wts::from_grid(sc.grid, r.step_ticks, &mask);
  const auto terms = mitl::timed_terms(d.independent, wts).value();
  const mitl::SynthesisProblem p{&wts, *wts.find(r.start), 0, terms};
  for (auto _ : state) benchmark::DoNotOptimize(mitl::synthesize(p));
  state.SetLabel(robot + ": " + mitl::to_string(mitl::independent_formula(d)));
}
BENCHMARK(BM_CaseStudyIndependentTaskSynthesis)->DenseRange(1, 4)->Unit(benchmark::kMicrosecond);

// Alg. 1 for one robot (including the a' search and the final synthesis).
void BM_CaseStudyDecompose(benchmark::State& state) {
  const std::string robot = "R" + std::to_string(state.range(0));
  const mitl::Mission m = mission(robot);
  int syntheses = 0;
  for (auto _ : state) {
    auto d = mitl::decompose(paper(), m);
    syntheses = d->syntheses;
    benchmark::DoNotOptimize(d);
  }
  state.counters["syntheses"] = syntheses;
  state.SetLabel(robot);
}
BENCHMARK(BM_CaseStudyDecompose)->DenseRange(1, 4)->Unit(benchmark::kMicrosecond);

// Every synthesis of a run: four decompositions plus the replans on delivery, done by the
// agents themselves, i.e. the whole single-process run minus nothing (the world is cheap).
void BM_CaseStudySimulation(benchmark::State& state) {
  for (auto _ : state) {
    mitl::World world(paper());
    mitl::InMemoryBus bus = mitl::in_memory_bus_for(paper());
    mitl::run_world(world, bus);
    benchmark::DoNotOptimize(world.recording());
  }
}
BENCHMARK(BM_CaseStudySimulation)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
