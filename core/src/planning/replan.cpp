/// \file replan.cpp
/// History-aware planning from the current tick (replan.hpp).
#include "mitl/planning/replan.hpp"

#include <algorithm>

#include "mitl/exchange/decompose.hpp"
#include "mitl/base/error.hpp"
#include "mitl/formula/monitor.hpp"

namespace mitl {
namespace {

std::string terms_text(const std::vector<MissionTerm>& terms, const std::vector<int>& which) {
  std::string out;
  for (int i : which) out += (out.empty() ? "" : " & ") + to_string(term_formula(terms.at(static_cast<std::size_t>(i))));
  return out;
}

Result<PlanFromNow, PlanRefusal> refuse(RejectReason reason, std::vector<int> terms, std::string detail) {
  return Result<PlanFromNow, PlanRefusal>::failure({reason, std::move(terms), std::move(detail)});
}

}  // namespace

PastStatus judge_past(const MissionTerm& term, const TimedPath& history, Tick now) {
  if (now < 0 || static_cast<Tick>(history.size()) < now)
    throw InvalidArgument("judge_past: history covers " + std::to_string(history.size()) + " ticks, not " +
                          std::to_string(now));
  if (term.cls != TermClass::Own) throw InvalidArgument("judge_past: not an own term");
  const Cell c = term.own_atom().cell;
  const Tick past_end = std::min(term.hi, now - 1);  // the recorded part of the window
  if (term.kind == TermKind::Always) {
    for (Tick k = term.lo; k <= past_end; ++k)
      if (history[static_cast<std::size_t>(k)] != c) return PastStatus::Lost;
    return term.hi < now ? PastStatus::Met : PastStatus::Open;
  }
  for (Tick k = term.lo; k <= past_end; ++k)
    if (history[static_cast<std::size_t>(k)] == c) return PastStatus::Met;
  return term.hi < now ? PastStatus::Lost : PastStatus::Open;
}

bool run_satisfies(const Scenario& scenario, const std::string& robot, const std::vector<Cell>& cells,
                   const std::vector<MissionTerm>& terms) {
  if (terms.empty()) return true;
  if (cells.empty()) return false;
  return run_satisfies(scenario, robot, TimedPath(cells), terms);
}

bool run_satisfies(const Scenario& scenario, const std::string& robot, const TimedPath& run,
                   const std::vector<MissionTerm>& terms) {
  if (terms.empty()) return true;
  if (run.empty()) return false;
  const Monitor monitor(std::map<std::string, TimedPath>{{robot, run}}, scenario.ticks_per_unit);
  return std::all_of(terms.begin(), terms.end(), [&](const MissionTerm& t) { return monitor.holds(term_formula(t), 0); });
}

Result<PlanFromNow, PlanRefusal> plan_from_history(const Scenario& scenario, const std::string& robot,
                                                   const Wts& wts, const TimedPath& history, Tick now,
                                                   const std::vector<MissionTerm>& terms,
                                                   const SynthesisLimits& limits) {
  if (now < 0 || static_cast<Tick>(history.size()) <= now)
    throw InvalidArgument("plan_from_history: history does not reach tick " + std::to_string(now));
  const Cell here = history[static_cast<std::size_t>(now)];
  const std::optional<StateId> start = wts.find(here);
  if (!start) throw InvalidArgument("plan_from_history: the current cell " + to_string(here) + " is not a state");

  std::vector<int> lost;
  std::vector<MissionTerm> open;   // judged Open: the planner's part
  std::vector<int> open_index;     // their indices in `terms`
  for (std::size_t i = 0; i < terms.size(); ++i) {
    switch (judge_past(terms[i], history, now)) {
      case PastStatus::Lost: lost.push_back(static_cast<int>(i)); break;
      case PastStatus::Met: break;
      case PastStatus::Open:
        open.push_back(terms[i]);
        open_index.push_back(static_cast<int>(i));
        break;
    }
  }
  if (!lost.empty())
    return refuse(RejectReason::Past, lost,
                  "already lost on the recorded run before tick " + std::to_string(now) + ": " + terms_text(terms, lost));

  auto timed = timed_terms(open, wts);
  if (!timed) {
    std::vector<int> which;
    for (int k : timed.error().conflict) which.push_back(open_index.at(static_cast<std::size_t>(k)));
    return refuse(RejectReason::Conflict, which, "not reachable: " + terms_text(terms, which));
  }
  for (TimedTerm& t : timed.value()) t.lo = std::max(t.lo, now);  // the past was judged above
  SynthesisProblem problem(&wts, *start, now, std::move(timed.value()));
  problem.limits = limits;
  auto plan = synthesize(problem);
  if (!plan) {
    if (plan.error().out_of_budget) return refuse(RejectReason::Budget, {}, plan.error().reason);
    std::vector<int> which;
    for (int k : plan.error().conflict) which.push_back(open_index.at(static_cast<std::size_t>(k)));
    return refuse(RejectReason::Conflict, which, terms_text(terms, which));
  }
  PlanFromNow out;
  out.earliest = plan->earliest;
  for (StateId s : plan->path) out.path.push_back(wts.label(s));

  // The Monitor, not the planner, has the last word: the recorded past, then the plan. Both
  // are held as changes, so the check costs time in the moves, not in the run's length.
  TimedPath run;
  for (const TimedPath::Change& c : history.changes()) {
    if (c.tick >= now) break;
    run.append(c.tick, c.cell);
  }
  for (const TimedPath::Change& c : out.path.changes()) run.append(now + c.tick, c.cell);
  run.extend(now + static_cast<Tick>(out.path.size()));
  if (!run_satisfies(scenario, robot, run, terms))
    return refuse(RejectReason::Budget, {}, "the planned run failed the monitor check (a planner bug: please report it)");
  return out;
}

UpdateResult update_plan(const UpdateInput& in) {
  if (!in.scenario || !in.wts || !in.history) throw InvalidArgument("update_plan: null scenario, wts or history");
  if (in.refused.size() != in.offered.size()) throw InvalidArgument("update_plan: refused and offered differ in size");
  const TimedPath& history = *in.history;
  UpdateResult res;
  res.outcomes.resize(in.offered.size());

  // Held obligations already lost (a move the world refused, say) cannot be helped; they must
  // not block the requests, so they leave the obligations.
  std::vector<MissionTerm> held;
  for (const MissionTerm& t : in.held)
    if (judge_past(t, history, in.now) != PastStatus::Lost) held.push_back(t);

  auto plan = [&](const std::vector<MissionTerm>& terms) {
    return plan_from_history(*in.scenario, in.robot, *in.wts, history, in.now, terms, in.limits);
  };
  // Requests refused before planning: not for us, outside the fragment, or lost in the past.
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < in.offered.size(); ++i) {
    if (in.refused[i]) {
      res.outcomes[i] = *in.refused[i];
      continue;
    }
    std::vector<int> lost;
    for (std::size_t k = 0; k < in.offered[i].size(); ++k)
      if (judge_past(in.offered[i][k], history, in.now) == PastStatus::Lost) lost.push_back(static_cast<int>(k));
    if (!lost.empty()) {
      res.outcomes[i] = {false, RejectReason::Past,
                         "window already lost on the recorded run before tick " + std::to_string(in.now) + ": " +
                             terms_text(in.offered[i], lost)};
      continue;
    }
    candidates.push_back(i);
  }

  std::vector<MissionTerm> chosen = held;
  std::optional<PlanFromNow> best;
  bool all_at_once = false;
  if (!candidates.empty()) {
    std::vector<MissionTerm> all = held;
    for (std::size_t i : candidates) all.insert(all.end(), in.offered[i].begin(), in.offered[i].end());
    if (auto p = plan(all); p) {
      best = std::move(p).value();
      chosen = std::move(all);
      all_at_once = true;
      for (std::size_t i : candidates) res.outcomes[i] = {true, RejectReason::None, {}};
    }
  }
  if (!all_at_once) {
    for (std::size_t i : candidates) {
      std::vector<MissionTerm> trial = chosen;
      trial.insert(trial.end(), in.offered[i].begin(), in.offered[i].end());
      auto p = plan(trial);
      if (p) {
        best = std::move(p).value();
        chosen = std::move(trial);
        res.outcomes[i] = {true, RejectReason::None, {}};
        continue;
      }
      // Neither the held terms nor this request are lost (both judged above), so the refusal
      // is a conflict (its terms named) or the planner's budget.
      const PlanRefusal& why = p.error();
      res.outcomes[i] = {false, why.reason, why.reason == RejectReason::Conflict ? terms_text(trial, why.terms) : why.detail};
    }
  }
  res.obligations = std::move(chosen);
  res.plan = std::move(best);
  return res;
}

}  // namespace mitl
