#include "mitl/world/lockstep.hpp"

#include <algorithm>
#include <map>
#include <limits>
#include <optional>
#include <queue>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace mitl {
namespace {

/// A robot's standing promise: the decision that made it and the links it was made on.
struct Promise {
  Decision decision;
  std::vector<std::size_t> linked;  ///< World::linked() of the observation it answered
  std::size_t cursor = 0;           ///< first entry of decision.moves not yet applied
  Cell next;                        ///< the promised `next` at the last tick it was applied for
  std::uint64_t generation = 0;     ///< tells this promise's queue entries from older ones'
};

/// A tick at which something happens to one robot's promise (a move, or its end).
struct Due {
  Tick tick;
  std::size_t robot;
  std::uint64_t generation;
  friend bool operator>(const Due& a, const Due& b) {
    return a.tick != b.tick ? a.tick > b.tick : a.robot > b.robot;
  }
};
using DueQueue = std::priority_queue<Due, std::vector<Due>, std::greater<>>;

/// The loop's state between rounds. Robots are named by roster position. A tick costs time in
/// what happens at it (robots asked, promised moves, link changes, mail), not in the roster:
/// a robot is looked at only when its promise ends or moves it, when its links may have
/// changed, when it has mail, or when it has no promise.
class Loop {
 public:
  Loop(World& world, AgentBus& bus, const TickCallback& on_tick, const LoopOptions& options)
      : world_(world), bus_(bus), on_tick_(on_tick), on_round_(options.on_round), give_tasks_(options.give_tasks),
        mode_(options.lookahead), promises_(world.size()),
        linked_(world.size()), lockstep_from_(world.size(), std::numeric_limits<Tick>::max()),
        mark_(world.size(), 0) {
    for (const auto& [name, t] : options.lockstep_from) lockstep_from_[world.index_of(name)] = t;
    for (std::size_t i = 0; i < world.size(); ++i)
      if (world.live(i)) unpromised_.insert(i);
    (void)world_.take_link_changes();  // nothing is promised yet
  }

  /// The next round to hold, advancing the world without one over every tick at which all
  /// robots are covered by their promises; nullopt when the run is over.
  std::optional<AgentBus::Round> next_round() {
    while (!world_.finished()) {
      const Tick t = world_.tick();
      if (give_tasks_) give_tasks_(world_);
      std::vector<std::size_t> ask = to_ask(t);
      if (!ask.empty()) {
        AgentBus::Round round{t, {}};
        for (const std::size_t i : ask) {
          if (promises_[i]) drop_promise(i);
          linked_[i] = world_.linked(i);
          ++stats_.asked[world_.scenario().robots[i].name];
          round.observations.emplace(world_.scenario().robots[i].name, world_.observation(i));
        }
        asked_ = std::move(ask);
        if (on_round_) sent_ = round.observations;  // the bus takes the round
        ++stats_.rounds;
        stats_.agent_steps += static_cast<std::int64_t>(round.observations.size());
        return round;
      }
      apply({});
    }
    return std::nullopt;
  }

  /// The decisions of a round, merged with the promised moves of its tick, applied to the world.
  std::optional<AgentBus::Round> advance(const std::map<std::string, Decision>& decisions) {
    const Tick t = world_.tick();
    if (on_round_) on_round_(t, sent_, decisions);
    std::vector<Act> acts;
    acts.reserve(asked_.size());
    for (const std::size_t i : asked_) {
      auto d = decisions.find(world_.scenario().robots[i].name);
      Act a;
      a.robot = i;
      if (d == decisions.end()) {
        a.kind = Act::Kind::Drop;
      } else {
        a.kind = Act::Kind::Decide;
        a.decision = &d->second;
        // A promise that would run past the robot's lockstep tick ends just before it.
        const Tick quiet = std::min(d->second.quiet_until, lockstep_from_[i] - 1);
        if (mode_ == Lookahead::On && quiet > t) {
          promise(i, d->second, quiet);
        }
      }
      acts.push_back(a);
    }
    asked_.clear();
    apply(std::move(acts));
    return next_round();
  }

  [[nodiscard]] const LoopStats& stats() const { return stats_; }

 private:
  void promise(std::size_t i, const Decision& d, Tick quiet_until) {
    Promise p;
    p.decision = d;
    p.decision.quiet_until = quiet_until;
    p.linked = std::move(linked_[i]);
    p.next = d.next;
    p.generation = ++generation_;
    ends_.push({quiet_until + 1, i, p.generation});
    schedule_move(i, p);
    promises_[i] = std::move(p);
    unpromised_.erase(i);
    moved_.push_back(i);  // its own decision's move is checked like a promised one
  }

  void drop_promise(std::size_t i) {
    promises_[i].reset();
    if (world_.live(i)) unpromised_.insert(i);
  }

  void schedule_move(std::size_t i, const Promise& p) {
    if (p.cursor < p.decision.moves.size()) moves_.push({p.decision.moves[p.cursor].tick, i, p.generation});
  }

  [[nodiscard]] bool current(const Due& e) const {
    return promises_[e.robot] && promises_[e.robot]->generation == e.generation && world_.live(e.robot);
  }

  /// The robots to ask at tick t, ascending: without a promise, at the end of theirs, with mail,
  /// with links other than promised, off their promised cell, or due according to the bus.
  std::vector<std::size_t> to_ask(Tick t) {
    std::vector<std::size_t> ask;
    auto add = [&](std::size_t i) {
      if (mark_[i] || !world_.live(i)) return;
      mark_[i] = 1;
      ask.push_back(i);
    };
    for (const std::size_t i : unpromised_) add(i);
    while (!ends_.empty() && ends_.top().tick <= t) {
      const Due e = ends_.top();
      ends_.pop();
      if (current(e)) add(e.robot);
    }
    for (const std::size_t i : world_.mail()) add(i);
    for (const std::size_t i : world_.tasked()) add(i);
    for (const std::size_t i : world_.take_link_changes())
      if (promises_[i] && world_.live(i) && world_.linked(i) != promises_[i]->linked) add(i);
    for (const std::size_t i : moved_)
      if (promises_[i] && world_.live(i) && world_.cell(i) != promises_[i]->next) add(i);
    moved_.clear();
    if (mode_ == Lookahead::On && promised_count() > 0)
      for (const std::string& name : bus_.due(t)) add(world_.index_of(name));
    for (const std::size_t i : ask) mark_[i] = 0;
    std::sort(ask.begin(), ask.end());
    return ask;
  }

  [[nodiscard]] std::size_t promised_count() const { return world_.alive().size() - unpromised_.size(); }

  /// Applies `acts` plus the promised moves of the current tick, then drops void promises.
  void apply(std::vector<Act> acts) {
    const Tick t = world_.tick();
    std::size_t first_promised = acts.size();
    while (!moves_.empty() && moves_.top().tick <= t) {
      const Due e = moves_.top();
      moves_.pop();
      if (!current(e)) continue;
      Promise& p = *promises_[e.robot];
      while (p.cursor < p.decision.moves.size() && p.decision.moves[p.cursor].tick <= t)
        p.next = p.decision.moves[p.cursor++].next;
      schedule_move(e.robot, p);
      Act a;
      a.robot = e.robot;
      a.kind = Act::Kind::Move;
      a.next = p.next;
      acts.push_back(a);
      moved_.push_back(e.robot);
    }
    if (first_promised != acts.size()) std::sort(acts.begin(), acts.end(), [](const Act& a, const Act& b) { return a.robot < b.robot; });
    const std::size_t alive_before = world_.alive().size();
    world_.advance(std::span<const Act>(acts));
    ++stats_.ticks;
    // A dropped robot's promise is void (it is never observed again). Drops are rare: look
    // only when the number of live robots changed.
    if (world_.alive().size() != alive_before || world_.alive().size() != alive_count_) {
      alive_count_ = world_.alive().size();
      for (std::size_t i = 0; i < world_.size(); ++i) {
        if (world_.live(i)) continue;
        promises_[i].reset();
        unpromised_.erase(i);
      }
    }
    if (on_tick_) on_tick_(world_);
  }

  World& world_;
  AgentBus& bus_;
  const TickCallback& on_tick_;
  const RoundCallback& on_round_;
  const std::function<void(World&)>& give_tasks_;
  std::map<std::string, Observation> sent_;       ///< the open round's observations (for on_round_)
  Lookahead mode_;
  std::vector<std::optional<Promise>> promises_;
  std::vector<std::vector<std::size_t>> linked_;  ///< links of the observation last sent
  std::vector<Tick> lockstep_from_;
  std::set<std::size_t> unpromised_;              ///< live robots without a promise
  std::vector<std::size_t> asked_;                ///< the open round's robots, ascending
  std::vector<std::size_t> moved_;                ///< robots a promise moved at the last tick
  std::vector<char> mark_;
  DueQueue ends_;                                 ///< quiet_until + 1 of each promise
  DueQueue moves_;                                ///< next promised move of each promise
  std::uint64_t generation_ = 0;
  LoopStats stats_;
  std::size_t alive_count_ = 0;
};

}  // namespace

LoopStats run_world(World& world, AgentBus& bus, const TickCallback& on_tick, Lookahead lookahead) {
  LoopOptions options;
  options.lookahead = lookahead;
  return run_world(world, bus, on_tick, options);
}

LoopStats run_world(World& world, AgentBus& bus, const TickCallback& on_tick, const LoopOptions& options) {
  Loop loop(world, bus, on_tick, options);
  if (std::optional<AgentBus::Round> first = loop.next_round()) {
    bus.drive(std::move(*first),
              [&](const std::map<std::string, Decision>& decisions) { return loop.advance(decisions); });
  }
  bus.finish(world.tick());
  world.evaluate();
  return loop.stats();
}

Scenario with_exchange(Scenario scenario, ExchangeMode mode) {
  scenario.exchange = mode;
  return scenario;
}

}  // namespace mitl
