// The lockstep world arbiter (docs/design.md §3): move validation, radio gating over the link graph,
// faults, recording, and the final verdict.
#include "mitl/world/world.hpp"

#include <algorithm>
#include <utility>

#include "mitl/base/error.hpp"
#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"

namespace mitl {
namespace {

/// A portable uniform draw in [0, 1): std::uniform_real_distribution is implementation-defined,
/// and a trace must not depend on the standard library it was produced with.
double unit_draw(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

EventKind report_type(AgentReport::Kind k) {
  switch (k) {
    case AgentReport::Kind::Plan: return EventKind::Plan;
    case AgentReport::Kind::Replan: return EventKind::Replan;
    case AgentReport::Kind::NoSolution: return EventKind::NoSolution;
  }
  return EventKind::NoSolution;  // unreachable: the wire admits only the three kinds
}

/// Why a move from `from` to `to` between tick t and t + 1 is refused; empty when it is legal.
std::string move_problem(const Scenario& sc, const RobotSpec& r, Cell from, Cell to, Tick t) {
  if (to == from) return {};
  const std::string what = "move " + to_string(from) + " -> " + to_string(to);
  if (!sc.grid.in_bounds(to)) return what + " leaves the grid";
  if (manhattan(from, to) != 1) return what + " is not to a 4-adjacent cell";
  const int step = effective_step_ticks(sc, r);
  if ((t + 1) % step != 0)
    return what + " is off a step boundary (tick " + std::to_string(t + 1) + " is not a multiple of " +
           std::to_string(step) + ")";
  const bool grounded = r.kind == RobotKind::Heavy || !r.flies;
  if (grounded && !sc.grid.is_free(to)) return what + " is onto an obstacle";
  return {};
}

std::vector<std::string> request_texts(const RadioMessage& m) {
  std::vector<std::string> out;
  out.reserve(m.requests.size());
  for (const Request& q : m.requests) out.push_back(q.formula);
  return out;
}

}  // namespace




World::World(const Scenario& scenario, WorldFaults faults, std::optional<Tick> end_tick)
    : sc_(scenario), faults_(std::move(faults)), rng_(faults_.seed) {
  if (!(faults_.loss >= 0 && faults_.loss <= 1)) throw InvalidArgument("World: loss must be in [0, 1]");
  for (const auto& [name, d] : faults_.delay) {
    if (!sc_.robot(name)) throw InvalidArgument("World: delay for unknown robot " + name);
    if (d < 0) throw InvalidArgument("World: negative delay for " + name);
  }
  for (const RobotSpec& r : sc_.robots) {
    if (pos_.count(r.name)) throw InvalidArgument("World: robot " + r.name + " appears twice");
    const bool grounded = r.kind == RobotKind::Heavy || !r.flies;
    if (!sc_.grid.in_bounds(r.start) || (grounded && !sc_.grid.is_free(r.start)))
      throw InvalidArgument("World: robot " + r.name + " starts on " + to_string(r.start) +
                            ", which is not a cell it may occupy");
    pos_[r.name] = r.start;
    alive_.insert(r.name);
    rec_.paths[r.name].push_back(r.start);
  }
  if (end_tick && *end_tick < 0) throw InvalidArgument("World: negative end tick");
  end_tick_ = end_tick ? *end_tick : default_end_tick(sc_);
}

std::map<std::string, Observation> World::observations() const {
  std::map<std::string, Observation> out;
  for (const RobotSpec& r : sc_.robots) {
    if (!alive(r.name)) continue;
    Observation& o = out[r.name];
    o.tick = tick_;
    o.cell = pos_.at(r.name);
    for (const RobotSpec& other : sc_.robots) {
      if (other.name == r.name || !alive(other.name)) continue;
      if (linked(sc_.grid, r, o.cell, other, pos_.at(other.name), sc_.metric)) o.linked.push_back(other.name);
    }
    std::sort(o.linked.begin(), o.linked.end());
  }
  // pending_ is in send order (send tick, sender roster order, outbox order), so is each inbox.
  for (const Pending& p : pending_) {
    if (p.deliver_at != tick_) continue;
    auto it = out.find(p.msg.recipient);
    if (it != out.end()) it->second.inbox.push_back(p.msg);
  }
  return out;
}

void World::drop(const std::string& robot, const std::string& reason) {
  if (!sc_.robot(robot)) throw InvalidArgument("World::drop: unknown robot " + robot);
  if (alive_.erase(robot) == 0) return;
  TraceEvent e;
  e.tick = tick_;
  e.type = EventKind::Drop;
  e.robot = robot;
  e.reason = reason;
  rec_.events.push_back(std::move(e));
}

void World::advance(const std::map<std::string, Decision>& decisions) {
  if (finished()) throw InvalidState("World::advance: the run ended at tick " + std::to_string(end_tick_));
  const Tick t = tick_;
  // Messages delivered at t were handed out by observations(); later ones stay in flight.
  std::erase_if(pending_, [&](const Pending& p) { return p.deliver_at <= t; });

  // Tick t: drops, the agents' reports, refused moves; robots in roster order.
  std::vector<std::pair<const RobotSpec*, const Decision*>> acting;
  std::map<std::string, Cell> next = pos_;
  for (const RobotSpec& r : sc_.robots) {
    if (!alive(r.name)) continue;
    auto it = decisions.find(r.name);
    if (it == decisions.end()) {
      drop(r.name, "missed deadline");
      continue;
    }
    const Decision& d = it->second;
    if (d.tick != t) {
      // A stale or early answer: acting on it would apply a move meant for another tick.
      TraceEvent e;
      e.tick = t;
      e.type = EventKind::InvalidMove;
      e.robot = r.name;
      e.reason = "decision for tick " + std::to_string(d.tick) + " received at tick " + std::to_string(t);
      rec_.events.push_back(std::move(e));
      continue;
    }
    for (const AgentReport& rep : d.reports) {
      TraceEvent e;
      e.tick = t;
      e.type = report_type(rep.kind);
      e.robot = r.name;
      e.ok = rep.accepted;
      e.mission = rep.mission;
      e.requests = rep.requests;
      // Recorded as reported, even when inconsistent with `requests` or `accepted`: the
      // world does not second-guess an agent, check_trace() reports such a trace.
      e.outcomes = rep.outcomes;
      rec_.events.push_back(std::move(e));
    }
    if (std::string why = move_problem(sc_, r, pos_.at(r.name), d.next, t); !why.empty()) {
      TraceEvent e;
      e.tick = t;
      e.type = EventKind::InvalidMove;
      e.robot = r.name;
      e.reason = std::move(why);
      rec_.events.push_back(std::move(e));
    } else {
      next[r.name] = d.next;
    }
    acting.emplace_back(&r, &d);
  }

  // Tick t + 1: positions, then the messages sent now over the links of t + 1.
  pos_ = std::move(next);
  tick_ = t + 1;
  for (const RobotSpec& r : sc_.robots) rec_.paths[r.name].push_back(pos_.at(r.name));

  for (const auto& [spec, d] : acting) {
    for (const RadioMessage& m : d->outbox) {
      TraceEvent e;
      e.tick = tick_;
      e.from = spec->name;
      e.to = m.recipient;
      e.seq = m.seq;
      const RobotSpec* to = sc_.robot(m.recipient);
      if (m.sender != spec->name || to == nullptr || to == spec) {
        e.type = EventKind::InvalidMessage;
        e.reason = m.sender != spec->name ? "sender field '" + m.sender + "' is not " + spec->name
                   : to == nullptr        ? "unknown recipient '" + m.recipient + "'"
                                          : "sent to itself";
        rec_.events.push_back(std::move(e));
        continue;
      }
      // One draw per valid message, whatever the links, so that the loss pattern depends only
      // on the seed and the message sequence.
      const bool lost = unit_draw(rng_) < faults_.loss;
      const char* why = nullptr;
      if (!alive(to->name)) {
        why = "recipient dropped";
      } else if (!linked(sc_.grid, *spec, pos_.at(spec->name), *to, pos_.at(to->name), sc_.metric)) {
        why = "not linked";
      } else if (lost) {
        why = "loss fault";
      }
      if (why != nullptr) {
        e.type = EventKind::Lost;
        e.reason = why;
        rec_.events.push_back(std::move(e));
        continue;
      }
      if (m.kind == MessageKind::Ack) {
        e.type = EventKind::Ack;
        e.ack_seq = m.ack_seq;
        e.accepted = m.accepted;
      } else {
        // Requests to the messenger are collected; requests to a heavy robot are delivered.
        e.type = to->kind == RobotKind::Agile ? EventKind::Collect : EventKind::Deliver;
        e.requests = request_texts(m);
      }
      rec_.events.push_back(std::move(e));
      auto delay = faults_.delay.find(to->name);
      pending_.push_back({tick_ + (delay == faults_.delay.end() ? 0 : delay->second), m});
    }
  }
}

void World::evaluate() { rec_.verdict = evaluate_missions(sc_, rec_.paths); }

}  // namespace mitl
