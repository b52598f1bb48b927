// term_timeline() against the Monitor: its verdict is the monitor's holds(term, 0); the tick it
// decides at is the first from which no change of the rest of the run (same length) changes
// the monitor's answer, and one tick earlier some change still does. Checked on hand-made
// corner cases, on random paths, and on the paper's case study against the trace's verdict.
#include "mitl/formula/term_timeline.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "mitl/agents/make_agent.hpp"
#include "mitl/base/error.hpp"
#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/world/lockstep.hpp"

namespace mitl {
namespace {

Formula parse(std::string_view text) {
  auto r = parse_formula(text);
  if (!r) throw InvalidArgument("test formula does not parse: " + r.error().format());
  return r.value();
}

using Dense = std::map<std::string, std::vector<Cell>>;

Monitor monitor_of(const Dense& run, int tpu) {
  JointRun j;
  j.paths = run;
  return Monitor(j, tpu);
}

constexpr Cell P{0, 0};
constexpr Cell Q{0, 1};

TEST(TermTimeline, HandMadeCases) {
  // R1 at P on ticks 2..4, elsewhere at Q; 8 ticks (H = 7).
  const Dense run{{"R1", {Q, Q, P, P, P, Q, Q, Q}}};
  const Monitor m = monitor_of(run, 1);
  const auto tl = [&](std::string_view text) { return term_timeline(m, parse(text), 1); };
  EXPECT_EQ(tl("F[1,6] R1@(0,0)"), (TermTimeline{"F[1,6] R1@(0,0)", true, 2}));   // first witness
  EXPECT_EQ(tl("F[5,6] R1@(0,0)").decided_at, 6);                                  // window closes
  EXPECT_FALSE(tl("F[5,6] R1@(0,0)").satisfied);
  EXPECT_EQ(tl("G[2,4] R1@(0,0)"), (TermTimeline{"G[2,4] R1@(0,0)", true, 4}));   // window closes
  EXPECT_EQ(tl("G[2,6] R1@(0,0)"), (TermTimeline{"G[2,6] R1@(0,0)", false, 5}));  // first failure
  // An empty window (the parser refuses one; the factories build it).
  const Interval reversed{TimeValue{3, 0}, TimeValue{2, 0}};
  EXPECT_EQ(term_timeline(m, make_always(reversed, make_atom("R1", P)), 1), (TermTimeline{"G[3,2] R1@(0,0)", true, 0}));
  EXPECT_EQ(term_timeline(m, make_eventually(reversed, make_atom("R1", P)), 1), (TermTimeline{"F[3,2] R1@(0,0)", false, 0}));
  // Past the run: the last position persists and the end of the run decides.
  EXPECT_EQ(tl("G[5,inf) R1@(0,1)"), (TermTimeline{"G[5,inf) R1@(0,1)", true, 7}));
  EXPECT_EQ(tl("F[5,inf) R1@(0,0)"), (TermTimeline{"F[5,inf) R1@(0,0)", false, 7}));
  EXPECT_EQ(tl("F[20,30] R1@(0,1)"), (TermTimeline{"F[20,30] R1@(0,1)", true, 7}));
  EXPECT_EQ(tl("G[20,inf) R1@(0,0)"), (TermTimeline{"G[20,inf) R1@(0,0)", false, 7}));
  EXPECT_EQ(tl("F[0,inf) R1@(0,0)").decided_at, 2);
  // Bounds are in time units: two ticks per unit.
  EXPECT_EQ(term_timeline(monitor_of(run, 2), parse("F[1,3] R1@(0,0)"), 2).decided_at, 2);
  EXPECT_EQ(tl("F[1,6] R1@(0,0)").status_at(1), TermStatus::Pending);
  EXPECT_EQ(tl("F[1,6] R1@(0,0)").status_at(2), TermStatus::Satisfied);
  EXPECT_EQ(tl("G[2,6] R1@(0,0)").status_at(9), TermStatus::Violated);
  EXPECT_STREQ(to_string(TermStatus::Pending), "pending");
}

TEST(TermTimeline, RejectsOtherShapes) {
  const Monitor m = monitor_of({{"R1", {P, Q}}}, 1);
  EXPECT_THROW((void)term_timeline(m, parse("R1@(0,0)"), 1), InvalidArgument);
  EXPECT_THROW((void)term_timeline(m, parse("F[0,1] G[0,1] R1@(0,0)"), 1), InvalidArgument);
  EXPECT_THROW((void)term_timeline(m, parse("F[0,1] R1@(0,0) & G[0,1] R1@(0,0)"), 1), InvalidArgument);
  EXPECT_THROW((void)term_timeline(m, parse("F[0.5,1] R1@(0,0)"), 1), InvalidArgument);  // off the tick grid
  EXPECT_THROW((void)term_timeline(m, parse("F[0,1] R9@(0,0)"), 1), InvalidArgument);    // unknown robot
}

/// A random term over robots R1..R3 on a 2x2 grid: F or G, a window that may be empty, open or
/// reach past the run, one to three atoms of distinct robots.
struct RandomTerm {
  Formula formula;
  std::vector<std::pair<std::string, Cell>> atoms;
};

RandomTerm random_term(std::mt19937_64& rng, int tpu, int ticks) {
  auto uni = [&](int lo, int hi) { return static_cast<int>(lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1))); };
  const int units = ticks / tpu + 3;
  const int a = uni(0, units);
  const int kind = uni(0, 9);
  const TimeValue lo{a, 0};
  const TimeValue hi = kind == 0 ? TimeValue::infinity()
                       : kind == 1 && a > 0 ? TimeValue{uni(0, a - 1), 0}  // empty
                                            : TimeValue{uni(a, units + 2), 0};
  RandomTerm t;
  std::vector<Formula> atoms;
  const int n = uni(1, 3);
  for (int i = 0; i < n; ++i) {
    const Cell c{uni(0, 1), uni(0, 1)};
    const std::string robot = "R" + std::to_string(i + 1);
    t.atoms.push_back({robot, c});
    atoms.push_back(make_atom(robot, c));
  }
  const Interval window{lo, hi};
  t.formula = uni(0, 1) ? make_eventually(window, make_conjunction(atoms)) : make_always(window, make_conjunction(atoms));
  return t;
}

TEST(TermTimeline, MatchesTheMonitorOnRandomPaths) {
  std::mt19937_64 rng(20240612);
  auto uni = [&](int lo, int hi) { return static_cast<int>(lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1))); };
  const auto random_cell = [&] { return Cell{uni(0, 1), uni(0, 1)}; };
  int decided_early = 0;
  for (int round = 0; round < 3000; ++round) {
    const int tpu = uni(1, 3);
    const int ticks = uni(1, 24);
    Dense run;
    // Robots mostly stay, so the atoms hold over stretches as in a real run.
    for (const char* r : {"R1", "R2", "R3"}) {
      std::vector<Cell>& p = run[r];
      p.push_back(random_cell());
      for (int k = 1; k < ticks; ++k) p.push_back(uni(0, 3) == 0 ? random_cell() : p.back());
    }
    const RandomTerm rt = random_term(rng, tpu, ticks);
    const Formula f = rt.formula;
    SCOPED_TRACE(to_string(f) + " tpu " + std::to_string(tpu) + " ticks " + std::to_string(ticks));
    const Monitor m = monitor_of(run, tpu);
    const TermTimeline tl = term_timeline(m, f, tpu);
    ASSERT_EQ(tl.satisfied, m.holds(f, 0));
    ASSERT_GE(tl.decided_at, 0);
    ASSERT_LE(tl.decided_at, m.horizon());
    if (tl.decided_at < m.horizon()) ++decided_early;

    // Decided: no change of the ticks after decided_at changes the monitor's answer.
    for (int k = 0; k < 4; ++k) {
      Dense other = run;
      for (auto& [robot, p] : other)
        for (std::size_t t = static_cast<std::size_t>(tl.decided_at) + 1; t < p.size(); ++t) p[t] = random_cell();
      ASSERT_EQ(monitor_of(other, tpu).holds(f, 0), tl.satisfied) << "changed after tick " << tl.decided_at;
    }
    // Not decided earlier: from decided_at on, the body held throughout or failed throughout
    // flips the answer (unless the window is empty, which nothing decides but the text).
    const Node& n = *f;
    const auto lo = n.interval.lo.to_ticks(tpu);
    const auto hi = n.interval.hi.to_ticks(tpu);
    const bool empty = !n.interval.unbounded() && *lo > *hi;
    if (empty) {
      EXPECT_EQ(tl.decided_at, 0);
      continue;
    }
    bool flips = false;
    for (bool body : {true, false}) {
      Dense other = run;
      for (std::size_t t = static_cast<std::size_t>(tl.decided_at); t < static_cast<std::size_t>(ticks); ++t) {
        for (const auto& [robot, c] : rt.atoms) other[robot][t] = c;
        if (!body) other[rt.atoms.front().first][t] = Cell{1 - rt.atoms.front().second.row, 0};
      }
      flips = flips || monitor_of(other, tpu).holds(f, 0) != tl.satisfied;
    }
    EXPECT_TRUE(flips) << "already decided before tick " << tl.decided_at;
  }
  EXPECT_GT(decided_early, 500) << "the random terms should often be decided before the end of the run";
}

TEST(TermTimeline, CaseStudyAgreesWithTheVerdict) {
  auto s = load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(s.ok()) << (s.ok() ? "" : s.error().format());
  World w(s.value());
  auto bus = in_memory_bus_for(s.value());
  run_world(w, bus);
  const Recording& rec = w.recording();
  const auto verdict = evaluate_missions(s.value(), rec.paths);
  ASSERT_EQ(verdict, rec.verdict);
  const auto timelines = mission_timelines(s.value(), rec.paths);
  ASSERT_EQ(timelines.size(), verdict.size());
  const Tick h = static_cast<Tick>(rec.paths.begin()->second.size()) - 1;
  int terms = 0;
  for (const auto& [robot, v] : verdict) {
    SCOPED_TRACE(robot);
    const auto& tls = timelines.at(robot);
    ASSERT_EQ(tls.size(), v.terms.size());
    std::string text;
    for (const RobotSpec& r : s->robots)
      if (r.name == robot) text = r.mission;
    auto mission = analyze_mission(s.value(), robot, text);
    ASSERT_TRUE(mission.ok());
    for (std::size_t i = 0; i < tls.size(); ++i) {
      const TermTimeline& tl = tls[i];
      const MissionTerm& term = mission->terms[i];
      SCOPED_TRACE(tl.term);
      EXPECT_EQ(tl.term, v.terms[i].term);
      EXPECT_EQ(tl.satisfied, v.terms[i].satisfied);
      EXPECT_GE(tl.decided_at, term.lo);
      EXPECT_LE(tl.decided_at, h);
      // Every term of the case study holds: an F when all its atoms first hold in the window,
      // a G when its window closes.
      ASSERT_TRUE(tl.satisfied);
      const auto all_at = [&](Tick t) {
        for (const MissionAtom& a : term.atoms)
          if (rec.paths.at(a.robot).at(t) != a.cell) return false;
        return true;
      };
      if (term.kind == TermKind::Always) {
        EXPECT_EQ(tl.decided_at, term.hi);
      } else {
        EXPECT_TRUE(all_at(tl.decided_at));
        for (Tick t = term.lo; t < tl.decided_at; ++t) EXPECT_FALSE(all_at(t)) << "an earlier witness at " << t;
      }
      ++terms;
    }
  }
  EXPECT_EQ(terms, 10);
}

}  // namespace
}  // namespace mitl
