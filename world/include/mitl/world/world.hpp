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
#include <unordered_map>
#include <vector>

#include "mitl/model/link.hpp"
#include "mitl/model/message.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/trace/recording.hpp"
#include "mitl/world/link_index.hpp"

namespace mitl {

/// Fault injection done by the world (there is no netem on our machines).
struct WorldFaults {
  double loss = 0;                       ///< probability that a radio message is dropped, 0..1
  std::uint64_t seed = 1;                ///< seed of the loss draws
  std::map<std::string, int> delay;      ///< recipient -> extra ticks before delivery
};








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
  void drop_robot(std::size_t i, const std::string& reason);

  Scenario sc_;  // a copy: callers often pass a temporary (e.g. with_exchange())
  WorldFaults faults_;
  std::mt19937_64 rng_;
  Tick tick_ = 0;
  Tick end_tick_ = 0;
  // Per-tick state is indexed by roster position: lookups by name in the loops over robots
  // would make a tick cost O(robots log robots) string comparisons.
  std::unordered_map<std::string, std::size_t> roster_;  // name -> roster position
  std::vector<std::size_t> by_name_;    // roster positions in name order (std::map's order)
  std::vector<std::size_t> name_rank_;  // roster position -> its place in by_name_
  std::vector<Cell> pos_;
  std::vector<char> live_;
  std::set<std::string> alive_;  // live_ by name, for alive()
  LinkIndex links_;              // the link graph of the live robots at tick_
  std::vector<Pending> pending_;
  Recording rec_;
};

}  // namespace mitl
