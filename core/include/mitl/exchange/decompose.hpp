#pragma once
/// \file decompose.hpp
/// Task decomposition (Sec. IV-1/2, Alg. 1, Eq. 4-6): a mission φi becomes an independent task
/// ϕi (own terms plus a promise per meet term) that Ri can satisfy alone inside its region,
/// and requests ϕi,j for the other robots.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mitl/formula/formula.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/planning/synth.hpp"

namespace mitl {

/// How the smallest feasible a' of an F-meet is found. Feasibility is monotone in a' (a later
/// start shortens the promise G[a',b]), so both give the same a'.
enum class ScanMethod {
  Linear,  ///< the paper's scan a' = a, a+1, ..., b
  Binary,  ///< binary search over the same candidates: O(log(b-a)) syntheses
};

/// The result of Alg. 1 for one robot.
struct Decomposition {
  std::string robot;
  std::vector<MissionTerm> independent;                       ///< ϕi: all Own terms of `robot`
  std::map<std::string, std::vector<MissionTerm>> requests;   ///< ϕi,j by target robot j
  int syntheses = 0;                                          ///< synthesis calls made
  Plan plan;                                                  ///< a run of ϕi in the region
  std::vector<Cell> path;                                     ///< plan.path as cells
};

/// Why a robot has no solution: its independent task is infeasible even with the latest a'.
struct NoSolution {
  std::vector<std::string> conflict;  ///< texts of a minimal set of conflicting terms of ϕi
  std::string reason;
  int syntheses = 0;
  /// true: the planner ran out of budget (too many terms for it); nothing is known about
  /// feasibility and `conflict` is empty.
  bool out_of_budget = false;
};

/// Optional statistics of one decompose() call, for timing studies (planning_study.hpp):
/// the wall time (steady clock) of every synthesize() call it made, in call order. Collecting
/// them changes nothing about the result.
struct DecomposeStats {
  std::vector<double> synthesis_s;
};

/// Runs Alg. 1 for `mission` (of robot mission.robot, which must be a heavy robot of
/// `scenario`): synthesis inside the robot's region from its start at tick 0. With `stats`,
/// the synthesis times are appended to it.
Result<Decomposition, NoSolution> decompose(const Scenario& scenario, const Mission& mission,
                                            ScanMethod method = ScanMethod::Binary, DecomposeStats* stats = nullptr);

/// The request ϕi,j of term `t` for the robot of `atom`: `t` with only that atom, operator
/// `kind`, interval `iv` (tick `lo` its start); own for its target robot.
MissionTerm request_term(const MissionTerm& t, const MissionAtom& atom, TermKind kind, Interval iv, Tick lo);

/// An F-meet found by split_terms(), for pass 2 to refine: its promise is own[slot], its
/// partner's F request meet_requests[partner][request].
struct FMeetSlot {
  std::size_t slot = 0;
  std::string partner;
  std::size_t request = 0;
};

/// Pass 1 of Alg. 1 (Eq. 4-5) over `terms`, in their order: own terms and every meet's promise
/// (G over the meeting cell on the owner's atom, for an F-meet to be refined) go to `own`;
/// collab terms' requests to `requests`; the partners' parts of meet terms to `meet_requests`
/// (decompose() passes `requests` twice: it does not tell them apart; an online task does,
/// split_task()). Returns the F-meets in term order.
std::vector<FMeetSlot> split_terms(const std::vector<MissionTerm>& terms, std::vector<MissionTerm>& own,
                                   std::map<std::string, std::vector<MissionTerm>>& requests,
                                   std::map<std::string, std::vector<MissionTerm>>& meet_requests);

/// The promise starts a' = a + k (k = 0..n, time units) of an F-meet whose promise is `base`
/// (G[a,b] on the owner's atom): n, the largest k with a + k <= b and k <= cap.
std::int64_t meet_candidates(const MissionTerm& base, std::int64_t cap);
/// `base` with its window starting at a + k (time units), its tick start `lo` recomputed.
MissionTerm meet_candidate(const MissionTerm& base, std::int64_t k, int ticks_per_unit);
/// The smallest k in 0..n for which `feasible(k)` holds, feasibility being monotone in k, by
/// `method`; -1 when not even k = n is feasible.
std::int64_t first_feasible(std::int64_t n, ScanMethod method, const std::function<bool(std::int64_t)>& feasible);

/// ϕi as a formula (cells as (row,col)), e.g. "G[7,10] R1@(1,3) & G[50,55] R1@(1,5)".
Formula independent_formula(const Decomposition& d);
/// A conjunction of terms as a formula (cells as (row,col)).
Formula terms_formula(const std::vector<MissionTerm>& terms);
/// One term as a formula (cells as (row,col)).
Formula term_formula(const MissionTerm& t);

}  // namespace mitl
