#include "mitl/world/lockstep.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mitl {
namespace {

/// A robot's standing promise: the decision that made it and the links it was made on.
struct Promise {
  Decision decision;
  std::vector<std::string> linked;
  std::size_t cursor = 0;  ///< first entry of decision.moves not yet passed
  Cell next;               ///< the promised `next` at the last tick it was applied for

  /// Whether `o` (of tick o.tick, after the previous ticks were applied from this promise) is
  /// the quiet observation the promise assumed.
  [[nodiscard]] bool covers(const Observation& o) const {
    return o.tick <= decision.quiet_until && o.inbox.empty() && o.cell == next && o.linked == linked;
  }
  /// The promised decision for tick t (ticks are asked in increasing order).
  /// Also advances `next` to it.
  Decision at(Tick t) {
    while (cursor < decision.moves.size() && decision.moves[cursor].tick <= t) next = decision.moves[cursor++].next;
    Decision d;
    d.tick = t;
    d.next = next;
    return d;
  }
};

/// The loop's state between rounds: promises, and the promised decisions of the round's tick.
class Loop {
 public:
  Loop(World& world, AgentBus& bus, const TickCallback& on_tick, const LoopOptions& options)
      : world_(world),
        bus_(bus),
        on_tick_(on_tick),
        mode_(options.lookahead),
        lockstep_from_(options.lockstep_from),
        alive_count_(world.alive().size()) {}

  /// The next round to hold, advancing the world without one over every tick at which all
  /// robots are covered by their promises; nullopt when the run is over.
  std::optional<AgentBus::Round> next_round() {
    while (!world_.finished()) {
      std::map<std::string, Observation> obs = world_.observations();
      std::vector<std::string> due;
      if (mode_ == Lookahead::On && !promises_.empty()) due = bus_.due();
      AgentBus::Round round{world_.tick(), {}};
      promised_.clear();
      for (auto& [name, o] : obs) {
        auto p = promises_.find(name);
        auto from = lockstep_from_.find(name);
        const bool asked = p == promises_.end() || !p->second.covers(o) ||
                           (from != lockstep_from_.end() && o.tick >= from->second) ||
                           std::find(due.begin(), due.end(), name) != due.end();
        if (!asked) {
          // Observations come in name order, so each promised decision goes at the end.
          promised_.emplace_hint(promised_.end(), name, p->second.at(o.tick));
          continue;
        }
        if (p != promises_.end()) promises_.erase(p);
        linked_[name] = o.linked;
        ++stats_.asked[name];
        round.observations.emplace(name, std::move(o));
      }
      if (!round.observations.empty()) {
        ++stats_.rounds;
        stats_.agent_steps += static_cast<std::int64_t>(round.observations.size());
        return round;
      }
      apply({});
    }
    return std::nullopt;
  }

  /// The decisions of a round, merged with the promised ones of its tick, applied to the world.
  std::optional<AgentBus::Round> advance(std::map<std::string, Decision> decisions) {
    if (mode_ == Lookahead::On) {
      for (const auto& [name, d] : decisions) {
        if (d.quiet_until <= d.tick) continue;
        Promise p{d, std::move(linked_[name]), 0, d.next};
        promises_.emplace(name, std::move(p));
      }
    }
    apply(std::move(decisions));
    return next_round();
  }

  [[nodiscard]] const LoopStats& stats() const { return stats_; }

 private:
  void apply(std::map<std::string, Decision> decisions) {
    decisions.merge(promised_);
    promised_.clear();
    world_.advance(decisions);
    ++stats_.ticks;
    // A dropped robot's promise is void (it is never observed again). Drops are rare: look
    // only when the number of live robots changed.
    if (world_.alive().size() != alive_count_) {
      alive_count_ = world_.alive().size();
      std::erase_if(promises_, [&](const auto& e) { return !world_.alive(e.first); });
    }
    if (on_tick_) on_tick_(world_);
  }

  World& world_;
  AgentBus& bus_;
  const TickCallback& on_tick_;
  Lookahead mode_;
  std::map<std::string, Tick> lockstep_from_;
  std::map<std::string, Promise> promises_;
  std::map<std::string, Decision> promised_;            ///< the open round's tick, robots not asked
  std::map<std::string, std::vector<std::string>> linked_;  ///< links of the observation last sent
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
