#pragma once
/// \file mission.hpp
/// A robot's mission in the fragment of Eq. (2)-(3): parsed, cells resolved against the
/// scenario, and split into own / collab / meet terms.
#include <string>
#include <string_view>
#include <vector>

#include "mitl/formula/formula.hpp"
#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/planning/synth.hpp"

namespace mitl {

/// How a term relates to the mission's owner Ri (Sec. III-B).
enum class TermClass {
  Own,     ///< only Ri's atom
  Collab,  ///< atoms of other robots only (F: exactly one robot; G: one or more)
  Meet,    ///< Ri's atom and others' (F: exactly one other robot)
};

/// Lower-case name: "own", "collab", "meet".
std::string_view to_string(TermClass c);

/// `robot @ cell`, resolved.
struct MissionAtom {
  std::string robot;
  Cell cell;
  friend bool operator==(const MissionAtom&, const MissionAtom&) = default;
};

/// One conjunct `F[a,b] ψ` or `G[a,b] ψ` with ψ a conjunction of atoms.
struct MissionTerm {
  TermKind kind = TermKind::Eventually;
  Interval interval;               ///< in time units, as written
  Tick lo = 0;                     ///< interval.lo in ticks
  Tick hi = 0;                     ///< interval.hi in ticks
  std::vector<MissionAtom> atoms;  ///< at most one per robot, owner's first when present
  TermClass cls = TermClass::Own;
  /// The owner's atom (Own, Meet) — precondition: cls != Collab.
  [[nodiscard]] const MissionAtom& own_atom() const { return atoms.front(); }
};

/// A mission in the fragment.
struct Mission {
  std::string robot;
  Formula formula;                 ///< resolved: every cell is a Coord
  std::vector<MissionTerm> terms;  ///< conjuncts in textual order
};

/// Replaces every REGION.INDEX and NAME cell of f by its (row,col), and checks that each atom
/// names a robot of the scenario and a free cell inside the grid. Diagnostics carry the
/// offending node's source range (caret_begin / caret_length relative to the formula text).
Result<Formula> resolve_cells(const Formula& f, const Scenario& scenario);

/// Checks that a resolved formula is in the fragment for owner `robot` and classifies its
/// terms. Outside the fragment (disjunction, negation, implication, until, nested temporal
/// operators, a term without a temporal operator, two atoms of one robot in a term, F over
/// several other robots, bounds off the tick grid) is a Diagnostic saying which.
Result<Mission> classify_mission(const Formula& resolved, std::string_view robot, const Scenario& scenario);

/// Parse + resolve + classify `text` as `robot`'s mission. Diagnostics name the scenario file,
/// the line of the mission in it (when `from_scenario`), the key robots.<R>.mission, and carry
/// a caret under the offending part of the formula.
Result<Mission> analyze_mission(const Scenario& scenario, std::string_view robot, std::string_view text,
                                bool from_scenario = true);

/// analyze_mission() for the online task scenario.tasks[index] (arrival order) as its robot's:
/// diagnostics name the key tasks[<i>].mission, i its place in the file, and the formula's line. Throws
/// InvalidArgument for an index out of range.
Result<Mission> analyze_task(const Scenario& scenario, std::size_t index);

/// The first mission (robots in file order) or online task (file order) of `scenario` that does
/// not analyze, as its Diagnostic; nullopt when every one does. Every command that runs a
/// scenario checks this first (exit 2).
std::optional<Diagnostic> first_invalid_formula(const Scenario& scenario);

/// The terms (all of them must be Own, else InvalidArgument) as synthesis terms over `wts`.
/// A term whose cell is not a state of `wts` (e.g. outside the allowed region) makes the set
/// infeasible: the failure lists those terms.
Result<std::vector<TimedTerm>, Infeasible> timed_terms(const std::vector<MissionTerm>& terms, const Wts& wts);

}  // namespace mitl
