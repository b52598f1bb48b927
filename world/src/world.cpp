// The lockstep world arbiter (docs/design.md §3): move validation, radio gating over the link graph,
// faults, recording, and the final verdict.
#include "mitl/world/world.hpp"

#include <algorithm>
#include <utility>

#include "mitl/base/error.hpp"
#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/formula/verdict.hpp"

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
    case AgentReport::Kind::Task: return EventKind::Task;
  }
  return EventKind::NoSolution;  // unreachable: the wire admits only these kinds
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
    : sc_(scenario), faults_(std::move(faults)), rng_(faults_.seed), links_(sc_.grid, sc_.metric, sc_.robots) {
  if (!(faults_.loss >= 0 && faults_.loss <= 1)) throw InvalidArgument("World: loss must be in [0, 1]");
  for (const auto& [name, d] : faults_.delay) {
    if (!sc_.robot(name)) throw InvalidArgument("World: delay for unknown robot " + name);
    if (d < 0) throw InvalidArgument("World: negative delay for " + name);
  }
  for (const RobotSpec& r : sc_.robots) {
    if (!roster_.emplace(r.name, pos_.size()).second) throw InvalidArgument("World: robot " + r.name + " appears twice");
    const bool grounded = r.kind == RobotKind::Heavy || !r.flies;
    if (!sc_.grid.in_bounds(r.start) || (grounded && !sc_.grid.is_free(r.start)))
      throw InvalidArgument("World: robot " + r.name + " starts on " + to_string(r.start) +
                            ", which is not a cell it may occupy");
    pos_.push_back(r.start);
    live_.push_back(1);
    alive_.insert(r.name);
    rec_.paths[r.name].push_back(r.start);
  }
  for (const RobotSpec& r : sc_.robots) path_of_.push_back(&rec_.paths[r.name]);
  link_changed_.assign(pos_.size(), 0);
  for (std::size_t i = 0; i < pos_.size(); ++i) {
    by_name_.push_back(i);
    links_.place(i, pos_[i]);
  }
  std::sort(by_name_.begin(), by_name_.end(),
            [&](std::size_t a, std::size_t b) { return sc_.robots[a].name < sc_.robots[b].name; });
  name_rank_.resize(by_name_.size());
  for (std::size_t k = 0; k < by_name_.size(); ++k) name_rank_[by_name_[k]] = k;
  refresh_links();
  if (end_tick && *end_tick < 0) throw InvalidArgument("World: negative end tick");
  end_tick_ = end_tick ? *end_tick : default_end_tick(sc_);
}

std::map<std::string, Observation> World::observations() const {
  std::map<std::string, Observation> out;
  // In name order, so that every insertion goes to the end of the map.
  for (const std::size_t i : by_name_)
    if (live_[i]) out.emplace_hint(out.end(), sc_.robots[i].name, observation(i));
  return out;
}

std::size_t World::index_of(const std::string& robot) const {
  auto it = roster_.find(robot);
  if (it == roster_.end()) throw InvalidArgument("World: unknown robot " + robot);
  return it->second;
}

Observation World::observation(std::size_t i) const {
  if (i >= pos_.size() || !live_[i]) throw InvalidArgument("World::observation: robot " + std::to_string(i) + " is not live");
  Observation o;
  o.tick = tick_;
  o.cell = pos_[i];
  // links_ holds live robots only and lists them by roster position; observations list names.
  std::vector<std::size_t> near = links_.linked(i);
  std::sort(near.begin(), near.end(), [&](std::size_t a, std::size_t b) { return name_rank_[a] < name_rank_[b]; });
  o.linked.reserve(near.size());
  for (const std::size_t j : near) o.linked.push_back(sc_.robots[j].name);
  // pending_ is in send order (send tick, sender roster order, outbox order), so is each inbox.
  if (std::binary_search(mail_.begin(), mail_.end(), i))
    for (const Pending& p : pending_)
      if (p.deliver_at == tick_ && p.msg.recipient == sc_.robots[i].name) o.inbox.push_back(p.msg);
  if (std::binary_search(tasked_.begin(), tasked_.end(), i))
    for (std::size_t k = given_now_; k < given_.size(); ++k)
      if (given_[k].robot == i) o.tasks.push_back(given_[k].mission);
  return o;
}

Result<std::size_t, std::string> World::give_task(const std::string& robot, const std::string& mission) {
  using R = Result<std::size_t, std::string>;
  const auto r = roster_.find(robot);
  if (r == roster_.end()) return R::failure("unknown robot '" + robot + "'");
  const std::size_t i = r->second;
  if (sc_.robots[i].kind != RobotKind::Heavy) return R::failure(robot + " is an agile robot; tasks go to heavy robots");
  if (!live_[i]) return R::failure(robot + " is no longer in the run");
  if (!sc_.horizon) return R::failure("the scenario has no horizon: tasks need one (the agile robots exchange until it)");
  if (tick_ > *sc_.horizon)
    return R::failure("the run is past its horizon (tick " + std::to_string(*sc_.horizon) + ")");
  if (mission.find_first_not_of(" \t\r\n") == std::string::npos) return R::failure("the formula is empty");
  // Checked on a scenario that has the task, as `mitl sim --tasks-from` will have it.
  Scenario with = sc_;
  TaskSpec t;
  t.at = tick_;
  t.at_text = ticks_as_time(tick_, sc_.ticks_per_unit);
  t.robot = robot;
  t.mission = mission;
  t.index = sc_.tasks.size();
  const std::size_t k = insert_task(with.tasks, std::move(t));
  if (auto m = analyze_task(with, k); !m) return R::failure(m.error().message);
  if (const Tick end = default_end_tick(with); end > end_tick_)
    return R::failure("its windows end after the run does (it would need tick " + std::to_string(end) + ", the run ends at " +
                      std::to_string(end_tick_) + ")");
  sc_.tasks = std::move(with.tasks);
  given_.push_back(GivenTask{tick_, i, mission});
  if (!std::binary_search(tasked_.begin(), tasked_.end(), i)) tasked_.insert(std::upper_bound(tasked_.begin(), tasked_.end(), i), i);
  return k;
}

std::vector<std::size_t> World::take_link_changes() {
  for (const std::size_t i : link_changes_) link_changed_[i] = 0;
  return std::exchange(link_changes_, {});
}

void World::refresh_links() {
  links_.refresh();
  for (const std::size_t i : links_.touched()) {
    if (link_changed_[i]) continue;
    link_changed_[i] = 1;
    link_changes_.push_back(i);
  }
}

const Recording& World::recording() const {
  if (synced_ != tick_) {
    for (TimedPath* p : path_of_) p->extend(tick_ + 1);
    synced_ = tick_;
  }
  return rec_;
}

void World::drop(const std::string& robot, const std::string& reason) {
  auto it = roster_.find(robot);
  if (it == roster_.end()) throw InvalidArgument("World::drop: unknown robot " + robot);
  drop_robot(it->second, reason);
}

void World::drop_robot(std::size_t i, const std::string& reason) {
  if (!live_[i]) return;
  const std::string& robot = sc_.robots[i].name;
  live_[i] = 0;
  alive_.erase(robot);
  links_.remove(i);
  refresh_links();
  mail_.erase(std::remove(mail_.begin(), mail_.end(), i), mail_.end());
  TraceEvent e;
  e.tick = tick_;
  e.type = EventKind::Drop;
  e.robot = robot;
  e.reason = reason;
  rec_.events.push_back(std::move(e));
}

void World::advance(const std::map<std::string, Decision>& decisions) {
  // Each live robot's decision, found in one merge of two name-ordered sequences; a live robot
  // without one is dropped.
  std::vector<const Decision*> decision_of(sc_.robots.size(), nullptr);
  auto next_decision = decisions.begin();
  for (const std::size_t i : by_name_) {
    const std::string& name = sc_.robots[i].name;
    while (next_decision != decisions.end() && next_decision->first < name) ++next_decision;
    if (next_decision != decisions.end() && next_decision->first == name) decision_of[i] = &next_decision->second;
  }
  std::vector<Act> acts;
  acts.reserve(sc_.robots.size());
  for (std::size_t i = 0; i < sc_.robots.size(); ++i) {
    if (!live_[i]) continue;
    Act a;
    a.robot = i;
    a.kind = decision_of[i] ? Act::Kind::Decide : Act::Kind::Drop;
    a.decision = decision_of[i];
    acts.push_back(a);
  }
  advance(std::span<const Act>(acts));
}

void World::record_reports(std::size_t i, const Decision& d, Tick t) {
  for (const AgentReport& rep : d.reports) {
    TraceEvent e;
    e.tick = t;
    e.type = report_type(rep.kind);
    e.robot = sc_.robots[i].name;
    e.ok = rep.accepted;
    e.mission = rep.mission;
    e.requests = rep.requests;
    // Recorded as reported, even when inconsistent with `requests` or `accepted`: the
    // world does not second-guess an agent, check_trace() reports such a trace.
    e.outcomes = rep.outcomes;
    rec_.events.push_back(std::move(e));
  }
}

void World::record_invalid_move(std::size_t i, Tick t, std::string why) {
  TraceEvent e;
  e.tick = t;
  e.type = EventKind::InvalidMove;
  e.robot = sc_.robots[i].name;
  e.reason = std::move(why);
  rec_.events.push_back(std::move(e));
}

void World::advance(std::span<const Act> acts) {
  if (finished()) throw InvalidState("World::advance: the run ended at tick " + std::to_string(end_tick_));
  for (std::size_t k = 0; k < acts.size(); ++k) {
    if (acts[k].robot >= pos_.size() || (k > 0 && acts[k].robot <= acts[k - 1].robot))
      throw InvalidArgument("World::advance: acts must name roster positions in ascending order");
    if (acts[k].kind == Act::Kind::Decide && acts[k].decision == nullptr)
      throw InvalidArgument("World::advance: a Decide act without a decision");
  }
  const Tick t = tick_;
  // Messages delivered at t were handed out by observations(); later ones stay in flight.
  std::erase_if(pending_, [&](const Pending& p) { return p.deliver_at <= t; });

  // Tick t: drops, the agents' reports, refused moves; robots in roster order.
  std::vector<std::pair<std::size_t, const Decision*>> acting;
  std::vector<std::pair<std::size_t, Cell>> moves;
  for (const Act& a : acts) {
    const std::size_t i = a.robot;
    const RobotSpec& r = sc_.robots[i];
    if (!live_[i]) continue;
    if (a.kind == Act::Kind::Drop) {
      drop_robot(i, "missed deadline");
      continue;
    }
    Cell to = a.next;
    if (a.kind == Act::Kind::Decide) {
      const Decision& d = *a.decision;
      if (d.tick != t) {
        // A stale or early answer: acting on it would apply a move meant for another tick.
        record_invalid_move(i, t, "decision for tick " + std::to_string(d.tick) + " received at tick " + std::to_string(t));
        continue;
      }
      record_reports(i, d, t);
      acting.emplace_back(i, &d);
      to = d.next;
    }
    if (std::string why = move_problem(sc_, r, pos_[i], to, t); !why.empty())
      record_invalid_move(i, t, std::move(why));
    else if (to != pos_[i])
      moves.emplace_back(i, to);
  }

  // Tick t + 1: positions, then the messages sent now over the links of t + 1. Only robots that
  // moved are re-placed (and their pairs re-evaluated); dropped robots left the index when they
  // were dropped. A path records the ticks where the cell changes; its length is synced when
  // the recording is read.
  tick_ = t + 1;
  given_now_ = given_.size();
  tasked_.clear();
  for (const auto& [i, c] : moves) {
    pos_[i] = c;
    path_of_[i]->append(tick_, c);
    links_.place(i, c);
  }
  last_moves_ = std::move(moves);
  refresh_links();

  for (const auto& [from, d] : acting) {
    const RobotSpec* spec = &sc_.robots[from];
    for (const RadioMessage& m : d->outbox) {
      TraceEvent e;
      e.tick = tick_;
      e.from = spec->name;
      e.to = m.recipient;
      e.seq = m.seq;
      const auto recipient = roster_.find(m.recipient);
      const RobotSpec* to = recipient == roster_.end() ? nullptr : &sc_.robots[recipient->second];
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
      if (!live_[recipient->second]) {
        why = "recipient dropped";
      } else if (!links_.linked(from, recipient->second)) {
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
        // Requests to a messenger are collected (from a heavy robot) or relayed (from another
        // messenger); requests to a heavy robot are delivered.
        e.type = to->kind == RobotKind::Heavy   ? EventKind::Deliver
                 : spec->kind == RobotKind::Agile ? EventKind::Relay
                                                  : EventKind::Collect;
        e.requests = request_texts(m);
      }
      rec_.events.push_back(std::move(e));
      auto delay = faults_.delay.find(to->name);
      pending_.push_back({tick_ + (delay == faults_.delay.end() ? 0 : delay->second), m});
    }
  }
  // Who has mail at the new tick (a recipient dropped before delivery gets none).
  mail_.clear();
  for (const Pending& p : pending_) {
    if (p.deliver_at != tick_) continue;
    const std::size_t j = roster_.at(p.msg.recipient);
    if (live_[j]) mail_.push_back(j);
  }
  std::sort(mail_.begin(), mail_.end());
  mail_.erase(std::unique(mail_.begin(), mail_.end()), mail_.end());
}

void World::evaluate() {
  (void)recording();  // paths synced to tick()
  rec_.verdict = evaluate_missions(sc_, rec_.paths);
}

}  // namespace mitl
