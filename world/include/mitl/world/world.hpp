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
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "mitl/base/result.hpp"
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

/// One robot's part in a tick, for World::advance(std::span<const Act>): robots are named by
/// their roster position (the scenario's robot order).
struct Act {
  enum class Kind {
    Decide,  ///< `decision` (reports, move, outbox), as from the agent
    Move,    ///< a promised decision: no reports, no messages, move to `next`
    Drop,    ///< the robot missed its deadline: it is dropped
  };
  std::size_t robot = 0;
  Kind kind = Kind::Move;
  const Decision* decision = nullptr;  ///< Decide only; must outlive the advance() call
  Cell next;                           ///< Move only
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

  /// Number of robots in the roster (live or not); roster position i is scenario().robots[i].
  [[nodiscard]] std::size_t size() const { return pos_.size(); }
  /// Roster position of `robot`; throws InvalidArgument for an unknown name.
  [[nodiscard]] std::size_t index_of(const std::string& robot) const;
  [[nodiscard]] bool live(std::size_t i) const { return live_.at(i) != 0; }
  [[nodiscard]] Cell cell(std::size_t i) const { return pos_.at(i); }
  /// The live robots linked with robot i at tick(), by roster position, ascending.
  [[nodiscard]] const std::vector<std::size_t>& linked(std::size_t i) const { return links_.linked(i); }
  /// Robot i's observation for tick() (as observations() has it); i must be live.
  [[nodiscard]] Observation observation(std::size_t i) const;
  /// (roster position, new cell) of every robot whose cell changed at tick(), by the last
  /// advance(), in roster order: what a journal records of a tick (journal_writer.hpp).
  [[nodiscard]] const std::vector<std::pair<std::size_t, Cell>>& last_moves() const { return last_moves_; }
  /// Roster positions of the live robots with a message delivered at tick(), ascending.
  [[nodiscard]] const std::vector<std::size_t>& mail() const { return mail_; }
  /// Roster positions of the robots whose links may have changed since the last call (a
  /// superset: every robot placed, moved or removed, and their old and new partners), and
  /// forgets them. Lets a caller follow the link graph without looking at every robot.
  [[nodiscard]] std::vector<std::size_t> take_link_changes();

  /// Applies the decisions for tick() and advances to tick() + 1. A live robot without a
  /// decision is dropped (event "drop", position frozen, no more messages). A move that is not
  /// to the same or a 4-adjacent cell, onto an obstacle (heavy, or agile that does not fly), or
  /// off a step boundary is refused (event "invalid_move", the robot stays). Outbox messages
  /// are checked against the link graph of tick() + 1 and recorded as events.
  void advance(const std::map<std::string, Decision>& decisions);

  /// advance() for the robots named in `acts` (ascending roster positions, each at most once);
  /// every other live robot stays where it is and sends nothing, as if it had decided so. This
  /// costs time in the acts, the moves and their neighbours, not in the roster: the loop's
  /// quiet ticks (lockstep.hpp) use it. Same events, in the same order, as advance() with the
  /// equivalent decisions. Throws InvalidArgument for an out-of-order or unknown position.
  void advance(std::span<const Act> acts);

  /// An operator's task for `robot`, arriving at tick() (live injection, docs/design.md "Online
  /// tasks"). Taken only as a scenario's task at that tick would be valid: a live heavy robot,
  /// a scenario with a horizon not yet passed, a formula that analyzes as the robot's task, and
  /// windows that end within the run (a task may not lengthen it: `mitl sim --tasks-from` must
  /// give the same run). Kept in scenario().tasks after every task arriving at or before tick()
  /// (so the trace lists it where a scenario's task of that arrival would be), and handed to the
  /// robot with its observation of tick(). Returns its place in scenario().tasks, or why not.
  Result<std::size_t, std::string> give_task(const std::string& robot, const std::string& mission);
  /// Robots (roster positions, ascending) given a task at tick(): they must be asked now.
  [[nodiscard]] const std::vector<std::size_t>& tasked() const { return tasked_; }
  /// Every live task taken so far, in the order given (what a journal records of them).
  [[nodiscard]] const std::vector<GivenTask>& given() const { return given_; }

  /// Drops a robot now (e.g. its process died); idempotent.
  void drop(const std::string& robot, const std::string& reason);

  /// Evaluates every heavy robot's original mission on the recorded run with the Monitor and
  /// stores it in recording().verdict. Call after finished().
  void evaluate();

  /// The recording up to tick(). Paths are extended to tick() + 1 ticks on demand (O(robots)
  /// when the tick changed since the last call); events() is the cheap view for every tick.
  [[nodiscard]] const Recording& recording() const;
  /// The events recorded so far (recording().events without syncing the paths).
  [[nodiscard]] const std::vector<TraceEvent>& events() const { return rec_.events; }
  [[nodiscard]] const Scenario& scenario() const { return sc_; }

 private:
  struct Pending {
    Tick deliver_at;
    RadioMessage msg;
  };
  void drop_robot(std::size_t i, const std::string& reason);
  void refresh_links();
  void record_reports(std::size_t i, const Decision& d, Tick t);
  void record_invalid_move(std::size_t i, Tick t, std::string why);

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
  std::vector<std::size_t> mail_;                // live recipients of deliveries at tick_
  std::vector<std::pair<std::size_t, Cell>> last_moves_;  // see last_moves()
  std::vector<std::size_t> link_changes_;        // see take_link_changes()
  std::vector<char> link_changed_;               // membership of link_changes_
  std::vector<TimedPath*> path_of_;              // roster position -> rec_.paths entry
  mutable Recording rec_;                        // paths hold changes; lengths synced lazily
  mutable Tick synced_ = -1;                     // tick_ at which the path lengths were synced
  std::vector<GivenTask> given_;    // every live task, in order; those of tick_ from given_now_
  std::size_t given_now_ = 0;
  std::vector<std::size_t> tasked_;  // robots given one at tick_, ascending, unique
};

}  // namespace mitl
