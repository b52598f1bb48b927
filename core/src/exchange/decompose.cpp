#include "mitl/exchange/decompose.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>

namespace mitl {
namespace {

// a + k time units, or nullopt on overflow.
std::optional<TimeValue> add_units(const TimeValue& a, std::int64_t k) {
  std::int64_t unit = 1;
  for (int i = 0; i < a.scale; ++i) unit *= 10;
  if (k > (std::numeric_limits<std::int64_t>::max() - a.mantissa) / unit) return std::nullopt;
  return TimeValue{a.mantissa + k * unit, a.scale};
}

struct Synth {
  const Wts& wts;
  StateId start;
  int calls = 0;
  DecomposeStats* stats = nullptr;  ///< when set, the time of each synthesize() call
  /// `earliest`: the run the robot will follow; false for the a' scan, which only asks "is
  /// there one" (cheaper).
  Result<Plan, Infeasible> run(const std::vector<MissionTerm>& terms, bool earliest = true) {
    ++calls;
    auto tt = timed_terms(terms, wts);
    if (!tt) return Result<Plan, Infeasible>::failure(tt.error());
    SynthesisProblem p(&wts, start, 0, std::move(tt.value()));
    p.earliest = earliest;
    if (!stats) return synthesize(p);
    const auto t0 = std::chrono::steady_clock::now();
    auto plan = synthesize(p);
    stats->synthesis_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return plan;
  }
};

}  // namespace

std::vector<FMeetSlot> split_terms(const std::vector<MissionTerm>& terms, std::vector<MissionTerm>& own,
                                   std::map<std::string, std::vector<MissionTerm>>& requests,
                                   std::map<std::string, std::vector<MissionTerm>>& meet_requests) {
  std::vector<FMeetSlot> f_meets;
  for (const MissionTerm& t : terms) {
    switch (t.cls) {
      case TermClass::Own:
        own.push_back(t);
        break;
      case TermClass::Collab:
        for (const auto& a : t.atoms) requests[a.robot].push_back(request_term(t, a, t.kind, t.interval, t.lo));
        break;
      case TermClass::Meet:
        // Promise: the owner stays on its cell over the window (G[a,b] for a G-meet; G[a',b]
        // for an F-meet, a' found by pass 2). The others only need to be there (G) or come by
        // (F) meanwhile. An F-meet gets its slot in `own` right away, so ϕi keeps the term order.
        own.push_back(request_term(t, t.own_atom(), TermKind::Always, t.interval, t.lo));
        for (std::size_t k = 1; k < t.atoms.size(); ++k)
          meet_requests[t.atoms[k].robot].push_back(request_term(t, t.atoms[k], t.kind, t.interval, t.lo));
        if (t.kind == TermKind::Eventually) {
          const std::string& partner = t.atoms.at(1).robot;
          f_meets.push_back({own.size() - 1, partner, meet_requests[partner].size() - 1});
        }
        break;
    }
  }
  return f_meets;
}

MissionTerm request_term(const MissionTerm& t, const MissionAtom& atom, TermKind kind, Interval iv, Tick lo) {
  MissionTerm out = t;
  out.kind = kind;
  out.interval = iv;
  out.lo = lo;
  out.atoms = {atom};
  out.cls = TermClass::Own;  // own for its target robot
  return out;
}

std::int64_t meet_candidates(const MissionTerm& base, std::int64_t cap) {
  std::int64_t n = 0;
  while (n < cap) {
    auto next = add_units(base.interval.lo, n + 1);
    if (!next || !(*next <= base.interval.hi)) break;
    ++n;
  }
  return n;
}

MissionTerm meet_candidate(const MissionTerm& base, std::int64_t k, int ticks_per_unit) {
  MissionTerm c = base;
  c.interval.lo = *add_units(base.interval.lo, k);
  c.lo = *c.interval.lo.to_ticks(ticks_per_unit);
  return c;
}

std::int64_t first_feasible(std::int64_t n, ScanMethod method, const std::function<bool(std::int64_t)>& feasible) {
  if (method == ScanMethod::Linear) {
    for (std::int64_t k = 0; k <= n; ++k)
      if (feasible(k)) return k;
    return -1;
  }
  if (!feasible(n)) return -1;
  std::int64_t lo = 0, hi = n;  // invariant: hi feasible, everything below lo infeasible
  while (lo < hi) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    if (feasible(mid)) hi = mid;
    else lo = mid + 1;
  }
  return hi;
}

Formula term_formula(const MissionTerm& t) {
  std::vector<Formula> atoms;
  for (const auto& a : t.atoms) atoms.push_back(make_atom(a.robot, a.cell));
  Formula psi = make_conjunction(atoms);
  return t.kind == TermKind::Eventually ? make_eventually(t.interval, psi) : make_always(t.interval, psi);
}

Formula terms_formula(const std::vector<MissionTerm>& terms) {
  std::vector<Formula> fs;
  for (const auto& t : terms) fs.push_back(term_formula(t));
  return make_conjunction(fs);
}

Formula independent_formula(const Decomposition& d) { return terms_formula(d.independent); }

Result<Decomposition, NoSolution> decompose(const Scenario& sc, const Mission& mission, ScanMethod method,
                                            DecomposeStats* stats) {
  const RobotSpec* me = sc.robot(mission.robot);
  if (!me || me->kind != RobotKind::Heavy) throw InvalidArgument("decompose: " + mission.robot + " is not a heavy robot");
  const Region* region = sc.region(me->region);
  const std::vector<bool> mask = region->mask(sc.grid);
  const Wts wts = Wts::from_grid(sc.grid, me->step_ticks, &mask);
  Synth synth{wts, *wts.find(me->start), 0, stats};

  Decomposition d;
  d.robot = mission.robot;
  // Pass 1 (Eq. 4-5): own terms, collab requests, G-meet promises and requests; F-meets get a
  // slot of their own right away so ϕi keeps the mission's term order.
  const std::vector<FMeetSlot> f_meets = split_terms(mission.terms, d.independent, d.requests, d.requests);
  // Pass 2 (Eq. 6): refine each F-meet's promise start a' in mission order. Only promises
  // refined so far and the own terms take part; later F-meets are not yet in ϕi.
  std::vector<bool> active(d.independent.size(), true);
  for (const FMeetSlot& m : f_meets) active[m.slot] = false;
  auto current = [&](std::size_t slot, const MissionTerm& candidate) {
    std::vector<MissionTerm> terms;
    for (std::size_t i = 0; i < d.independent.size(); ++i)
      if (i == slot) terms.push_back(candidate);
      else if (active[i]) terms.push_back(d.independent[i]);
    return terms;
  };
  for (const FMeetSlot& meet : f_meets) {
    const std::size_t slot = meet.slot;
    const MissionTerm base = d.independent[slot];
    // Candidates a' = a + k, k = 0..n with a + n <= b. For b = inf the candidates stop where
    // feasibility can no longer change: past every other term's last finite tick plus a trip
    // across the region, the promise G[a',inf) only asks to reach c and stay.
    std::int64_t cap = std::numeric_limits<std::int64_t>::max();
    if (base.hi >= kTickInfinity) {
      Tick last = 0;
      for (const MissionTerm& t : mission.terms) last = std::max(last, t.hi < kTickInfinity ? t.hi : t.lo);
      const Tick beyond = last + static_cast<Tick>(wts.size() + 1) * wts.step_ticks() - base.lo;
      cap = std::max<Tick>(0, (beyond + sc.ticks_per_unit - 1) / sc.ticks_per_unit);
    }
    const std::int64_t n = meet_candidates(base, cap);
    auto candidate = [&](std::int64_t k) { return meet_candidate(base, k, sc.ticks_per_unit); };
    // An undecided candidate (out of budget) counts as infeasible: a' only grows, which keeps
    // the promise satisfiable by whatever plan is found in the end.
    const std::int64_t found =
        first_feasible(n, method, [&](std::int64_t k) { return synth.run(current(slot, candidate(k)), false).ok(); });
    if (found < 0) {
      // Not even the weakest promise G[b,b] fits: the final synthesis below names the conflict.
      d.independent[slot] = candidate(n);
      active[slot] = true;
      break;
    }
    d.independent[slot] = candidate(found);
    active[slot] = true;
    // The partner's request narrows to the promise window: F[a',b] Rj@c.
    MissionTerm& r = d.requests[meet.partner].at(meet.request);
    r.interval.lo = d.independent[slot].interval.lo;
    r.lo = d.independent[slot].lo;
  }
  auto plan = synth.run(d.independent);
  if (!plan) {
    NoSolution ns;
    ns.reason = plan.error().reason;
    ns.syntheses = synth.calls;
    ns.out_of_budget = plan.error().out_of_budget;
    for (int i : plan.error().conflict) ns.conflict.push_back(to_string(term_formula(d.independent.at(static_cast<std::size_t>(i)))));
    return Result<Decomposition, NoSolution>::failure(std::move(ns));
  }
  d.syntheses = synth.calls;
  d.plan = std::move(plan).value();
  d.path.reserve(d.plan.path.size());
  for (StateId s : d.plan.path) d.path.push_back(wts.label(s));
  return d;
}

}  // namespace mitl
