#pragma once
/// \file world.hpp
/// The world arbiter's logic (docs/design.md §3), free of clocks and middleware: validates moves,
/// computes the link graph, gates radio messages over links, applies faults (loss, delay),
/// records the joint run and events, and evaluates every mission at the end.
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mitl/message.hpp"
#include "mitl/scenario.hpp"

namespace mitl {

/// Fault injection done by the world (there is no netem on our machines).
struct WorldFaults {
  double loss = 0;                       ///< probability that a radio message is dropped, 0..1
  std::uint64_t seed = 1;                ///< seed of the loss draws
  std::map<std::string, int> delay;      ///< recipient -> extra ticks before delivery
};

/// One recorded event. Which fields are used depends on `type`:
///  collect / deliver: from, to, seq, requests (formula texts);
///  ack: from, to, seq, ack_seq, accepted;
///  lost: from, to, seq, reason ("not linked", "loss fault", "recipient dropped");
///  invalid_message: from, to, seq, reason (refused: wrong sender field, unknown recipient);
///  plan / replan / no_solution: robot, ok (written "accepted"), mission, requests;
///  replan also: outcomes, one per entry of requests in the same order (what became of each);
///  drop: robot, reason; invalid_move: robot, reason.
struct TraceEvent {
  Tick tick = 0;
  std::string type;
  std::string from, to, robot;
  std::uint32_t seq = 0;
  std::vector<std::string> requests;
  std::vector<bool> accepted;
  /// plan/replan: accepted. For a replan: switched to a new run, i.e. some outcome is accepted.
  bool ok = false;
  /// replan: per delivered request, as the agent reported it (AgentReport::outcomes).
  std::vector<RequestOutcome> outcomes;
  std::string mission;
  std::string reason;
  std::uint32_t ack_seq = 0;  ///< ack: the acknowledged message's seq
  friend bool operator==(const TraceEvent&, const TraceEvent&) = default;
};

/// Verdict of one mission term under the monitor.
struct TermVerdict {
  std::string term;  ///< the term's text, cells as written in the mission
  bool satisfied = false;
};
struct RobotVerdict {
  bool satisfied = false;
  std::vector<TermVerdict> terms;
};

/// Everything a run produced, the deterministic part of a trace.
struct Recording {
  std::map<std::string, std::vector<Cell>> paths;  ///< dense, tick 0 .. end
  std::vector<TraceEvent> events;                  ///< in tick order, then in order of occurrence
  std::map<std::string, RobotVerdict> verdict;     ///< heavy robots with a mission
};

/// Link predicate of docs/design.md §2: a senses b when dist(a,b) <= a's radius under the metric and,
/// for a heavy robot a, the segment between the cell centres touches no obstacle cell
/// (supercover; end cells excluded). Two robots are linked when either senses the other.
bool senses(const Grid& grid, const RobotSpec& a, Cell pa, Cell pb, SensingMetric metric);
bool linked(const Grid& grid, const RobotSpec& a, Cell pa, const RobotSpec& b, Cell pb, SensingMetric metric);

/// Ticks per move of robot r: r.step_ticks, or when it is 0 (a hand-built scenario) the
/// default of docs/design.md §2 (heavy: ticks_per_unit, agile: 1).
int effective_step_ticks(const Scenario& scenario, const RobotSpec& r);

/// The default last tick of a run: the largest window end (in ticks) over the missions of all
/// heavy robots plus the largest heavy step. Throws InvalidArgument when a mission does not
/// pass analyze_mission().
Tick default_end_tick(const Scenario& scenario);

/// Monitors every heavy robot's mission (robots without one are skipped) on `paths`. Terms are
/// the top-level conjuncts as written; a robot is satisfied when all its terms are. Throws
/// InvalidArgument when a mission does not pass analyze_mission() or a robot has no path.
std::map<std::string, RobotVerdict> evaluate_missions(const Scenario& scenario,
                                                      const std::map<std::string, std::vector<Cell>>& paths);

/// Lockstep world. Usage: while (!finished()) { obs = observations(); ...; advance(decisions); }
class World {
 public:
  /// `end_tick`: last tick of the run; when nullopt, the largest window end of all missions
  /// (in ticks) plus one step of the slowest heavy robot.
  World(const Scenario& scenario, WorldFaults faults = {}, std::optional<Tick> end_tick = std::nullopt);

  [[nodiscard]] Tick tick() const { return tick_; }
  [[nodiscard]] Tick end_tick() const { return end_tick_; }
  [[nodiscard]] bool finished() const { return tick_ >= end_tick_; }
  [[nodiscard]] bool alive(const std::string& robot) const { return alive_.count(robot) > 0; }
  [[nodiscard]] const std::set<std::string>& alive() const { return alive_; }

  /// Observations for tick(), one per live robot: own cell, linked robots (live ones), and the
  /// messages delivered now (sent earlier, over a link at their send tick, not lost).
  [[nodiscard]] std::map<std::string, Observation> observations() const;

  /// Applies the decisions for tick() and advances to tick() + 1. A live robot without a
  /// decision is dropped (event "drop", position frozen, no more messages). A move that is not
  /// to the same or a 4-adjacent cell, onto an obstacle (heavy, or agile that does not fly), or
  /// off a step boundary is refused (event "invalid_move", the robot stays). Outbox messages
  /// are checked against the link graph of tick() + 1 and recorded as events.
  void advance(const std::map<std::string, Decision>& decisions);

  /// Drops a robot now (e.g. its process died); idempotent.
  void drop(const std::string& robot, const std::string& reason);

  /// Evaluates every heavy robot's original mission on the recorded run with the Monitor and
  /// stores it in recording().verdict. Call after finished().
  void evaluate();

  [[nodiscard]] const Recording& recording() const { return rec_; }
  [[nodiscard]] const Scenario& scenario() const { return sc_; }

 private:
  struct Pending {
    Tick deliver_at;
    RadioMessage msg;
  };
  Scenario sc_;  // a copy: callers often pass a temporary (e.g. with_exchange())
  WorldFaults faults_;
  std::mt19937_64 rng_;
  Tick tick_ = 0;
  Tick end_tick_ = 0;
  std::map<std::string, Cell> pos_;
  std::set<std::string> alive_;
  std::vector<Pending> pending_;
  Recording rec_;
};

}  // namespace mitl
