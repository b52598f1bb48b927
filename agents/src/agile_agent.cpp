#include "mitl/agents/agile_agent.hpp"

#include <algorithm>

#include "mitl/exchange/sweep.hpp"
#include "mitl/formula/mission.hpp"

namespace mitl {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

std::shared_ptr<const AgileAgent::Context> AgileAgent::make_context(const Scenario& scenario, const std::string& robot) {
  auto ctx = std::make_shared<AgileAgent::Context>();
  ctx->sc = scenario;
  ctx->me = ctx->sc.robot(robot);
  if (!ctx->me || ctx->me->kind != RobotKind::Agile) throw InvalidArgument("AgileAgent: " + robot + " is not an agile robot");
  // Once, not per region per step: next_region() asks for every region's owner.
  for (const Region& reg : ctx->sc.regions) {
    std::string owner;
    for (const RobotSpec& r : ctx->sc.robots)
      if (r.kind == RobotKind::Heavy && r.region == reg.name) owner = r.name;
    ctx->owners.push_back(owner);
  }
  ctx->plan = agile_plan(ctx->sc);
  const AgileShare& mine = *ctx->plan.share(robot);
  ctx->chain.assign(ctx->sc.regions.size(), false);
  ctx->deliver.assign(ctx->sc.regions.size(), false);
  for (int i : mine.chain) ctx->chain[static_cast<std::size_t>(i)] = true;
  for (int i : mine.deliver) ctx->deliver[static_cast<std::size_t>(i)] = true;
  for (const AgileShare& other : ctx->plan.shares) {
    if (other.robot != robot) ctx->others.push_back(other.robot);
    for (int i : other.deliver) {
      const std::string& heavy = ctx->owners[static_cast<std::size_t>(i)];
      if (!heavy.empty()) ctx->deliverer.emplace(heavy, other.robot);
    }
  }
  return ctx;
}

AgileAgent::AgileAgent(const Scenario& scenario, const std::string& robot)
    : ctx_(make_context(scenario, robot)), sc_(ctx_->sc), me_(ctx_->me), name_(robot) {
  // Round 1 collects the chain only (every region with one agile robot).
  visited_.assign(sc_.regions.size(), false);
  for (std::size_t i = 0; i < sc_.regions.size(); ++i) visited_[i] = !ctx_->chain[i];
  reopened_.assign(sc_.regions.size(), false);
}

std::string AgileAgent::owner(int region) const { return ctx_->owners.at(static_cast<std::size_t>(region)); }

bool AgileAgent::needs(const std::string& heavy) const {
  if (heavy.empty()) return false;
  // round 1 visits only the chain (next_region marks the rest visited).
  if (round_ == 1) return !collected_.count(heavy);
  auto c = carried_.find(heavy);
  return (c != carried_.end() && !c->second.empty()) || in_flight_.count(heavy);
}

void AgileAgent::start_sweep(Cell from) {
  const Region& reg = sc_.regions.at(static_cast<std::size_t>(region_));
  const SweepParams params{me_->sensing_radius, me_->hatch, me_->flies, sc_.metric};
  std::vector<Cell> lanes = serpentine(sc_.grid, reg, params, from);
  route_.clear();
  if (!lanes.empty()) {
    for (const Cell& c : travel(sc_.grid, from, lanes.front(), me_->flies)) route_.push_back(c);
    for (std::size_t i = 1; i < lanes.size(); ++i) route_.push_back(lanes[i]);
  }
  ++sweeps_;
  mode_ = Mode::Sweep;
}

bool AgileAgent::continues() const {
  // Continual exchange (docs/design.md "Online tasks"): with a horizon, rounds follow each other
  // until it, as long as a region of the chain has a heavy robot to collect from. Partition
  // robots meet once per round pair, meeting k by AgilePlan::meet_by + k period.
  if (!sc_.horizon || now_ >= *sc_.horizon) return false;
  for (std::size_t i = 0; i < sc_.regions.size(); ++i)
    if (ctx_->chain[i] && !owner(static_cast<int>(i)).empty()) return true;
  return false;
}

void AgileAgent::begin_round1() {
  round_ = 1;
  if (ctx_->plan.meets()) {
    // The next meeting: new relays, new acknowledgements (a relay already heard for it stays).
    ++meeting_;
    relays_.clear();
    relay_acked_.clear();
  }
  for (std::size_t i = 0; i < sc_.regions.size(); ++i) {
    visited_[i] = !ctx_->chain[i];
    reopened_[i] = false;
  }
  collected_.clear();
  region_ = -1;
}

void AgileAgent::begin_round2() {
  round_ = 2;
  for (std::size_t i = 0; i < sc_.regions.size(); ++i) visited_[i] = !ctx_->deliver[i];
  region_ = -1;
}

int AgileAgent::most_urgent_region(Cell from) const {
  // The nearest region, as `paper` would take, unless serving it first makes a region whose
  // requests are due sooner come too late while going there directly would not.
  const SweepParams params{me_->sensing_radius, me_->hatch, me_->flies, sc_.metric};
  const int nearest = closest_region(sc_.regions, visited_, from, params);
  if (nearest < 0) return -1;
  const Tick step = me_->step_ticks;
  auto reach = [&](std::size_t i, Cell at) {
    const auto corners = start_corners(sc_.regions[i], params);
    int d = manhattan(corners[0], at);
    for (const Cell& c : corners) d = std::min(d, manhattan(c, at));
    return static_cast<Tick>(d) * step;
  };
  const std::vector<Cell> sweep = serpentine(sc_.grid, sc_.regions[static_cast<std::size_t>(nearest)], params, from);
  const Cell after = sweep.empty() ? from : sweep.back();
  const Tick done_nearest = now_ + reach(static_cast<std::size_t>(nearest), from) +
                            static_cast<Tick>(sweep.empty() ? 0 : sweep.size() - 1) * step;
  int best = nearest;
  Tick best_due = kPromiseForever;
  for (std::size_t i = 0; i < sc_.regions.size(); ++i) {
    if (visited_[i] || static_cast<int>(i) == nearest) continue;
    const auto due = due_.find(owner(static_cast<int>(i)));
    if (due == due_.end() || due->second >= best_due) continue;
    const bool in_time_now = now_ + reach(i, from) <= due->second;
    const bool late_after = done_nearest + reach(i, after) > due->second;
    if (in_time_now && late_after) {
      best = static_cast<int>(i);
      best_due = due->second;
    }
  }
  return best;
}

void AgileAgent::next_region(Cell from) {
  if (region_ >= 0) visited_[static_cast<std::size_t>(region_)] = true;
  // Regions with nothing to do this round count as visited: no detour for them.
  for (;;) {
    for (std::size_t i = 0; i < sc_.regions.size(); ++i)
      if (!visited_[i] && !needs(owner(static_cast<int>(i)))) visited_[i] = true;
    const bool urgent = round_ == 2 && sc_.exchange == ExchangeMode::Direct;
    region_ = urgent ? most_urgent_region(from)
                     : closest_region(sc_.regions, visited_, from,
                                      SweepParams{me_->sensing_radius, me_->hatch, me_->flies, sc_.metric});
    if (region_ >= 0) break;
    if (round_ == 2 && continues()) {
      begin_round1();
      continue;
    }
    if (round_ == 2) {
      mode_ = Mode::Done;
      route_.clear();
      return;
    }
    if (ctx_->plan.meets()) {
      // Collected: to the meeting cell, where the other agile robots get their chains' requests.
      mode_ = Mode::Meet;
      route_.clear();
      for (const Cell& c : travel(sc_.grid, from, *ctx_->plan.meeting, me_->flies)) route_.push_back(c);
      return;
    }
    begin_round2();
  }
  sweeps_ = 0;
  start_sweep(from);
}

void AgileAgent::reopen_for(const std::vector<Request>& requests) {
  // A bundle collected late (its robot was missed in round 1): the regions of round 2 it has
  // requests for come back once each, if this robot delivers there. Requests for another
  // partition chain stay carried: the relays of this pair are over; a continual exchange
  // relays them at the next meeting (docs/design.md §3b, "Continual exchange").
  for (const Request& r : requests)
    for (std::size_t i = 0; i < sc_.regions.size(); ++i)
      if (owner(static_cast<int>(i)) == r.target && ctx_->deliver[i] && visited_[i] && !reopened_[i] &&
          static_cast<int>(i) != region_) {
        visited_[i] = false;
        reopened_[i] = true;
      }
}

void AgileAgent::carry(const std::vector<Request>& requests) {
  for (const Request& r : requests) {
    carried_[r.target].push_back(r);
    if (sc_.exchange != ExchangeMode::Direct) continue;
    // When the request must be there: a G window's start, an F window's end (unparsable or
    // unbounded: never urgent). The recipient judges it; this only orders the visits.
    Tick due = kPromiseForever;
    if (const RobotSpec* t = sc_.robot(r.target); t != nullptr && t->kind == RobotKind::Heavy) {
      if (auto m = analyze_mission(sc_, r.target, r.formula, false))
        for (const MissionTerm& term : m->terms)
          due = std::min(due, term.kind == TermKind::Always ? term.lo : (term.interval.unbounded() ? kPromiseForever : term.hi));
    }
    auto [it, fresh] = due_.emplace(r.target, due);
    if (!fresh) it->second = std::min(it->second, due);
  }
}

bool AgileAgent::meet(const Observation& obs, Decision& out) {
  for (const std::string& other : ctx_->others) {
    if (!contains(obs.linked, other) || relay_acked_.count(other)) continue;
    auto f = relays_.find(other);
    if (f == relays_.end()) {
      // Everything carried for the heavy robots the other one delivers to; possibly nothing,
      // which it must hear all the same to know it has every relay.
      InFlight relay{next_seq_++, {}};
      for (auto& [target, list] : carried_) {
        auto d = ctx_->deliverer.find(target);
        if (d == ctx_->deliverer.end() || d->second != other) continue;
        relay.requests.insert(relay.requests.end(), list.begin(), list.end());
        list.clear();
        due_.erase(target);
      }
      f = relays_.emplace(other, std::move(relay)).first;
    }
    out.outbox.push_back(requests_to(other, f->second));  // resent every tick in range until acknowledged
  }
  if (!route_.empty()) return false;
  if (obs.tick >= ctx_->plan.leave_by + meeting_ * ctx_->plan.period) return true;  // a robot that never came: go without it
  return std::all_of(ctx_->others.begin(), ctx_->others.end(), [&](const std::string& o) {
    const auto h = relay_heard_.find(o);
    return h != relay_heard_.end() && h->second >= meeting_ && relay_acked_.count(o);
  });
}

void AgileAgent::receive(const Observation& obs, Decision& out) {
  for (const RadioMessage& msg : obs.inbox) {
    if (msg.recipient != name_) continue;
    const bool from_agile = contains(ctx_->others, msg.sender);
    if (msg.kind == MessageKind::Requests) {
      // A bundle of requests from a heavy robot, or a relay from another agile robot: keep it
      // (once), always acknowledge.
      if (seen_.insert({msg.sender, msg.seq}).second) {
        if (from_agile) relay_heard_[msg.sender] = meeting_ + (round_ == 2 && mode_ != Mode::Meet ? 1 : 0);
        else collected_.insert(msg.sender);
        carry(msg.requests);
        if (round_ == 2 && !from_agile && !ctx_->others.empty()) reopen_for(msg.requests);
      }
      out.outbox.push_back(ack_for(msg, name_, next_seq_++));
    } else if (msg.kind == MessageKind::Ack && from_agile) {
      auto it = relays_.find(msg.sender);
      if (it != relays_.end() && it->second.seq == msg.ack_seq) relay_acked_.insert(msg.sender);
    } else if (msg.kind == MessageKind::Ack) {
      auto it = in_flight_.find(msg.sender);
      if (it != in_flight_.end() && it->second.seq == msg.ack_seq) in_flight_.erase(it);
    }
  }
}

void AgileAgent::send_deliveries(const Observation& obs, Decision& out) {
  // Round 2 delivers; with exchange: eager round 1 also delivers what it already carries.
  if (round_ == 1 && sc_.exchange != ExchangeMode::Eager) return;
  for (const std::string& heavy : obs.linked) {
    auto c = carried_.find(heavy);
    if (!in_flight_.count(heavy) && c != carried_.end() && !c->second.empty()) {
      in_flight_[heavy] = {next_seq_++, std::move(c->second)};
      c->second.clear();
      due_.erase(heavy);
    }
    auto f = in_flight_.find(heavy);
    if (f == in_flight_.end()) continue;
    out.outbox.push_back(requests_to(heavy, f->second));  // resent every tick in range until acknowledged
  }
}

RadioMessage AgileAgent::requests_to(const std::string& recipient, const InFlight& bundle) const {
  RadioMessage m;
  m.sender = name_;
  m.recipient = recipient;
  m.seq = bundle.seq;
  m.kind = MessageKind::Requests;
  m.requests = bundle.requests;
  return m;
}

void AgileAgent::promise(const Observation& obs, Decision& d) const {
  // The agent is deterministic: a copy fed the quiet observations decides what this one will.
  // Bounded, so that a decision stays small and a step cheap; the world asks again after it.
  constexpr Tick kHorizon = 2048;
  constexpr std::size_t kMaxMoves = 256;
  AgileAgent ahead(*this);
  Cell cell = d.next;
  Tick t = obs.tick + 1;
  // One quiet observation, its tick and cell updated: copying the linked names every tick
  // would cost more than the step itself.
  Observation quiet{t, cell, obs.linked, {}, {}};
  for (; t <= obs.tick + kHorizon; ++t) {
    quiet.tick = t;
    quiet.cell = cell;
    const bool was_done = ahead.mode_ == Mode::Done;
    const Decision q = ahead.act(quiet);
    if (!q.outbox.empty() || !q.reports.empty()) break;
    if (q.next != cell) {
      if (d.moves.size() == kMaxMoves) break;
      d.moves.push_back({t, q.next});
    }
    cell = q.next;
    // Done for a whole tick and silent on these links: nothing of what a quiet tick reads will
    // change again. Not the tick it became done: it acted on part of the tick in its earlier
    // mode (it may, say, have started round 2 only after the deliveries were due, and deliver
    // to a robot in range on the next tick).
    if (was_done && ahead.mode_ == Mode::Done) {
      d.quiet_until = kPromiseForever;
      return;
    }
  }
  d.quiet_until = t - 1;
}

Decision AgileAgent::act(const Observation& obs) {
  now_ = obs.tick;
  Decision out;
  out.tick = obs.tick;
  out.next = obs.cell;
  receive(obs, out);
  send_deliveries(obs, out);
  if (!started_) {
    started_ = true;
    next_region(obs.cell);
  }
  if (mode_ == Mode::Done) return out;

  if (mode_ == Mode::Meet) {
    if (meet(obs, out)) {
      begin_round2();
      next_region(obs.cell);
      if (mode_ == Mode::Done) return out;
    } else if (route_.empty()) {
      return out;  // wait on the meeting cell
    }
  }
  if (mode_ == Mode::Exchange) {
    const std::string p = owner(region_);
    const bool heard = std::any_of(obs.inbox.begin(), obs.inbox.end(), [&](const RadioMessage& m) { return m.sender == p; });
    if (obs.tick - exchange_since_ > kExchangeTimeout) {
      next_region(obs.cell);  // it does not answer: never wait forever
    } else if (!needs(p)) {
      // Done. While it still resends (our ack was lost) stay so the new ack can reach it.
      if (heard && contains(obs.linked, p)) return out;
      next_region(obs.cell);
    } else if (!contains(obs.linked, p)) {
      // Lost the robot before finishing: sweep the region again (bounded).
      if (sweeps_ < kMaxSweeps) start_sweep(obs.cell);
      else next_region(obs.cell);
    } else {
      return out;  // stay in range while the exchange completes
    }
  }
  if (mode_ == Mode::Sweep && !needs(owner(region_))) next_region(obs.cell);  // served on the way
  if (mode_ == Mode::Sweep && contains(obs.linked, owner(region_))) {
    mode_ = Mode::Exchange;
    exchange_since_ = obs.tick;
    return out;
  }
  if (mode_ == Mode::Sweep && route_.empty()) {
    if (sweeps_ < kMaxSweeps) start_sweep(obs.cell);
    else next_region(obs.cell);
  }
  if (mode_ == Mode::Done || route_.empty()) return out;
  if ((obs.tick + 1) % me_->step_ticks != 0) return out;  // moves only at step boundaries
  out.next = route_.front();
  route_.pop_front();
  return out;
}

}  // namespace mitl
