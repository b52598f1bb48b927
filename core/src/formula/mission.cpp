#include "mitl/formula/mission.hpp"

#include <algorithm>
#include <set>

#include "mitl/formula/formula_parser.hpp"

namespace mitl {
namespace {

Diagnostic at(const Node& n, std::string message) {
  Diagnostic d;
  d.message = std::move(message);
  d.caret_begin = n.range.begin;
  d.caret_length = std::max(1, n.range.end - n.range.begin);
  return d;
}

// Rebuilds f with resolved cells; returns the first problem found.
Result<Formula> resolve(const Formula& f, const Scenario& sc) {
  const Node& n = *f;
  if (n.op == Op::Atom) {
    if (!sc.robot(n.robot)) return Result<Formula>::failure(at(n, "unknown robot '" + n.robot + "'"));
    Cell c{};
    if (const Cell* p = n.cell.coord()) {
      c = *p;
    } else if (const auto* ri = std::get_if<CellRef::RegionIndex>(&n.cell.ref)) {
      const Region* reg = sc.region(ri->region);
      if (!reg) return Result<Formula>::failure(at(n, "unknown region '" + ri->region + "'"));
      auto cell = reg->free_cell(sc.grid, ri->index);
      if (!cell)
        return Result<Formula>::failure(at(n, "region " + ri->region + " has only " +
                                                  std::to_string(reg->free_cells(sc.grid).size()) +
                                                  " free cells, index " + std::to_string(ri->index) + " is out of range"));
      c = *cell;
    } else {
      const auto& name = std::get<CellRef::Named>(n.cell.ref).name;
      auto it = sc.cells.find(name);
      if (it == sc.cells.end()) return Result<Formula>::failure(at(n, "unknown cell name '" + name + "'"));
      c = it->second;
    }
    if (!sc.grid.in_bounds(c))
      return Result<Formula>::failure(at(n, "cell " + to_string(c) + " is outside the " + std::to_string(sc.grid.rows()) +
                                                "x" + std::to_string(sc.grid.cols()) + " grid"));
    if (!sc.grid.is_free(c)) return Result<Formula>::failure(at(n, "cell " + to_string(c) + " is an obstacle"));
    auto out = std::make_shared<Node>(n);
    out->cell = CellRef{CellRef::Coord{c}};
    return Formula(out);
  }
  if (n.kids.empty()) return f;
  auto out = std::make_shared<Node>(n);
  for (auto& k : out->kids) {
    auto r = resolve(k, sc);
    if (!r) return r;
    k = r.value();
  }
  return Formula(out);
}

}  // namespace

std::string_view to_string(TermClass c) {
  switch (c) {
    case TermClass::Own: return "own";
    case TermClass::Collab: return "collab";
    case TermClass::Meet: return "meet";
  }
  return "?";
}

Result<Formula> resolve_cells(const Formula& f, const Scenario& scenario) { return resolve(f, scenario); }

Result<Mission> classify_mission(const Formula& resolved, std::string_view robot, const Scenario& sc) {
  Mission m;
  m.robot = std::string(robot);
  m.formula = resolved;
  auto fail = [](const Node& n, std::string msg) { return Result<Mission>::failure(at(n, std::move(msg))); };
  for (const Formula& term : conjuncts(resolved)) {
    const Node& t = *term;
    if (t.op == Op::True) continue;  // `true` conjuncts add nothing
    if (t.op != Op::Eventually && t.op != Op::Always) {
      const char* what = t.op == Op::Or ? "a disjunction"
                         : t.op == Op::Not ? "a negation"
                         : t.op == Op::Implies ? "an implication"
                         : t.op == Op::Until ? "an until"
                         : t.op == Op::Atom ? "an atom without F[a,b] or G[a,b]"
                                            : "a constant";
      return fail(t, std::string("outside the fragment: ") + what +
                         " at the top level (a mission is a conjunction of F[a,b] ψ and G[a,b] ψ terms)");
    }
    MissionTerm mt;
    mt.kind = t.op == Op::Eventually ? TermKind::Eventually : TermKind::Always;
    mt.interval = t.interval;
    // An infinite hi becomes kTickInfinity ticks. A finite bound must stay below it, or the
    // planner and the world (which see only ticks) would take [a,b] for [a,inf) or an
    // unbounded window for an empty one (lo > hi).
    auto lo = t.interval.lo.to_ticks(sc.ticks_per_unit);
    auto hi = t.interval.hi.to_ticks(sc.ticks_per_unit);
    const bool beyond = (lo && *lo >= kTickInfinity) || (hi && !t.interval.unbounded() && *hi >= kTickInfinity);
    if (!lo || !hi || beyond)
      return fail(t, "interval " + to_string(t.interval) + " does not land on the tick grid (ticks_per_unit = " +
                         std::to_string(sc.ticks_per_unit) + ") or is too large");
    mt.lo = *lo;
    mt.hi = *hi;
    std::set<std::string> seen;
    for (const Formula& a : conjuncts(t.kids.at(0))) {
      if (a->op != Op::Atom) {
        const bool temporal = a->op == Op::Eventually || a->op == Op::Always || a->op == Op::Until;
        return fail(*a, temporal ? "outside the fragment: nested temporal operator"
                                 : "outside the fragment: ψ must be a conjunction of atoms R@cell");
      }
      if (!seen.insert(a->robot).second)
        return fail(*a, "outside the fragment: two atoms of robot " + a->robot + " in one term");
      mt.atoms.push_back({a->robot, *a->cell.coord()});
    }
    auto own = std::find_if(mt.atoms.begin(), mt.atoms.end(), [&](const MissionAtom& x) { return x.robot == robot; });
    if (own != mt.atoms.end()) std::rotate(mt.atoms.begin(), own, own + 1);
    const bool has_own = own != mt.atoms.end();
    const std::size_t others = mt.atoms.size() - (has_own ? 1 : 0);
    if (has_own && others == 0) {
      mt.cls = TermClass::Own;
    } else if (has_own) {
      if (mt.kind == TermKind::Eventually && others > 1)
        return fail(t, "outside the fragment: F over several other robots (a meet under F may involve one other robot)");
      mt.cls = TermClass::Meet;
    } else {
      if (mt.kind == TermKind::Eventually && others > 1)
        return fail(t, "outside the fragment: F over several other robots (they would have to be there simultaneously)");
      mt.cls = TermClass::Collab;
    }
    for (const auto& a : mt.atoms) {
      const RobotSpec* r = sc.robot(a.robot);
      if (r && r->kind != RobotKind::Heavy)
        return fail(t, "robot " + a.robot + " is the agile robot; missions may only constrain heavy robots");
    }
    m.terms.push_back(std::move(mt));
  }
  return m;
}

namespace {

/// Parse + resolve + classify, diagnostics located at `key` (at `where` in the scenario file
/// when set, else on the command line).
Result<Mission> analyze_at(const Scenario& sc, std::string_view robot, std::string_view text, const std::string& key,
                           const SourceLocation* where) {
  auto locate = [&](Diagnostic d) {
    if (d.source_line.empty()) d.source_line = std::string(text);
    if (d.caret_length == 0) d.caret_length = 1;
    if (where != nullptr) {
      d.file = sc.file;
      // The caret is relative to the formula; the column points into the YAML line.
      d.line = where->line;
      d.column = where->column + d.caret_begin;
    } else {
      d.line = 0;
      d.column = d.caret_begin + 1;
    }
    d.key = key;
    return Result<Mission>::failure(std::move(d));
  };
  auto parsed = parse_formula(text);
  if (!parsed) {
    Diagnostic d = parsed.error();
    return locate(std::move(d));
  }
  auto resolved = resolve_cells(parsed.value(), sc);
  if (!resolved) return locate(resolved.error());
  auto mission = classify_mission(resolved.value(), robot, sc);
  if (!mission) return locate(mission.error());
  return mission;
}

}  // namespace

Result<Mission> analyze_mission(const Scenario& sc, std::string_view robot, std::string_view text, bool from_scenario) {
  if (!from_scenario) return analyze_at(sc, robot, text, "--mission", nullptr);
  const RobotSpec* r = sc.robot(robot);
  SourceLocation unknown;
  return analyze_at(sc, robot, text, "robots." + std::string(robot) + ".mission", r ? &r->mission_location : &unknown);
}

Result<Mission> analyze_task(const Scenario& sc, std::size_t index) {
  if (index >= sc.tasks.size()) throw InvalidArgument("analyze_task: no task " + std::to_string(index));
  const TaskSpec& t = sc.tasks[index];
  return analyze_at(sc, t.robot, t.mission, "tasks[" + std::to_string(t.index) + "].mission", &t.mission_location);
}

std::optional<Diagnostic> first_invalid_formula(const Scenario& sc) {
  for (const RobotSpec& r : sc.robots)
    if (r.kind == RobotKind::Heavy && !r.mission.empty())
      if (auto m = analyze_mission(sc, r.name, r.mission); !m) return m.error();
  std::vector<std::size_t> by_file(sc.tasks.size());
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) by_file[sc.tasks[i].index] = i;
  for (std::size_t i : by_file)
    if (auto m = analyze_task(sc, i); !m) return m.error();
  return std::nullopt;
}

Result<std::vector<TimedTerm>, Infeasible> timed_terms(const std::vector<MissionTerm>& terms, const Wts& wts) {
  std::vector<TimedTerm> out;
  Infeasible bad;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const MissionTerm& t = terms[i];
    if (t.cls != TermClass::Own) throw InvalidArgument("timed_terms: term " + std::to_string(i) + " is not an own term");
    auto s = wts.find(t.own_atom().cell);
    if (!s) {
      bad.conflict.push_back(static_cast<int>(i));
      continue;
    }
    out.push_back({t.kind, *s, t.lo, t.hi});
  }
  if (!bad.conflict.empty()) {
    bad.reason = "the cell of term " + std::to_string(bad.conflict.front()) + " is not reachable in the allowed region";
    return Result<std::vector<TimedTerm>, Infeasible>::failure(std::move(bad));
  }
  return out;
}

}  // namespace mitl
