#include "mitl/heavy_agent.hpp"

#include <algorithm>

#include "mitl/synth.hpp"

namespace mitl {

HeavyAgent::HeavyAgent(const Scenario& scenario, const std::string& robot, ScanMethod scan)
    : sc_(scenario), name_(robot), scan_(scan), world_(Wts::from_grid(scenario.grid, 1)) {
  const RobotSpec* me = sc_.robot(robot);
  if (!me || me->kind != RobotKind::Heavy) throw InvalidArgument("HeavyAgent: " + robot + " is not a heavy robot");
  world_ = Wts::from_grid(sc_.grid, me->step_ticks);
  if (const RobotSpec* a = sc_.agile()) agile_ = a->name;
  plan_ = {me->start};
}

Cell HeavyAgent::planned(Tick t) const {
  const Tick k = t - plan_start_;
  if (k <= 0) return plan_.front();
  if (k >= static_cast<Tick>(plan_.size())) return plan_.back();
  return plan_[static_cast<std::size_t>(k)];
}

bool HeavyAgent::done(const MissionTerm& t, Tick now) const {
  // A G term is over once its window has passed (the run we followed kept it); an F term as
  // soon as we stood on its cell inside its window. Terms in progress stay.
  if (t.kind == TermKind::Always) return t.hi < now;
  const Cell c = t.own_atom().cell;
  for (Tick k = std::max<Tick>(t.lo, 0); k <= std::min<Tick>(t.hi, now) && k < static_cast<Tick>(history_.size()); ++k)
    if (history_[static_cast<std::size_t>(k)] == c) return true;
  return false;
}

void HeavyAgent::start(const Observation& obs, Decision& out) {
  started_ = true;
  const RobotSpec& me = *sc_.robot(name_);
  if (me.mission.empty()) {
    solved_ = true;
    return;
  }
  auto mission = analyze_mission(sc_, name_, me.mission, true);
  if (!mission) throw InvalidArgument("HeavyAgent: mission of " + name_ + " is invalid: " + mission.error().format());
  auto dec = decompose(sc_, mission.value(), scan_);
  if (!dec) {
    std::string conflict;
    for (const auto& c : dec.error().conflict) conflict += (conflict.empty() ? "" : " & ") + c;
    out.reports.push_back({AgentReport::Kind::NoSolution, false, conflict, {}});
    return;
  }
  solved_ = true;
  obligations_ = dec->independent;
  plan_ = dec->path;
  plan_start_ = obs.tick;
  for (const auto& [target, terms] : dec->requests)
    outgoing_.push_back({name_, target, to_string(terms_formula(terms))});
  out.reports.push_back({AgentReport::Kind::Plan, true, to_string(independent_formula(dec.value())), {}});
}

void HeavyAgent::on_delivery(const RadioMessage& msg, const Observation& obs, Decision& out) {
  RadioMessage ack = ack_for(msg, name_, next_seq_++);
  ack.accepted.assign(msg.requests.size(), false);

  // Parse what we can; a request that is not for us or not in the fragment is rejected.
  std::vector<std::vector<MissionTerm>> offered(msg.requests.size());
  std::vector<bool> usable(msg.requests.size(), false);
  for (std::size_t i = 0; i < msg.requests.size(); ++i) {
    const Request& r = msg.requests[i];
    if (r.target != name_) continue;
    auto m = analyze_mission(sc_, name_, r.formula, false);
    if (!m) continue;
    usable[i] = std::all_of(m->terms.begin(), m->terms.end(), [](const MissionTerm& t) { return t.cls == TermClass::Own; });
    if (usable[i]) offered[i] = m->terms;
  }
  std::vector<MissionTerm> remaining;
  for (const MissionTerm& t : obligations_)
    if (!done(t, obs.tick)) remaining.push_back(t);

  const StateId here = *world_.find(obs.cell);
  auto try_plan = [&](const std::vector<MissionTerm>& terms) -> Result<Plan, Infeasible> {
    auto tt = timed_terms(terms, world_);
    if (!tt) return Result<Plan, Infeasible>::failure(tt.error());
    return synthesize({&world_, here, obs.tick, tt.value()});
  };
  // All requests at once first; if that fails, accept greedily in delivery order so one
  // impossible request does not sink the others.
  std::vector<MissionTerm> all = remaining;
  for (std::size_t i = 0; i < offered.size(); ++i)
    if (usable[i]) all.insert(all.end(), offered[i].begin(), offered[i].end());
  std::vector<MissionTerm> chosen = remaining;
  std::optional<Plan> best;
  if (solved_) {
    if (auto p = try_plan(all); p) {
      best = std::move(p).value();
      chosen = all;
      for (std::size_t i = 0; i < usable.size(); ++i) ack.accepted[i] = usable[i];
    } else {
      for (std::size_t i = 0; i < offered.size(); ++i) {
        if (!usable[i]) continue;
        std::vector<MissionTerm> trial = chosen;
        trial.insert(trial.end(), offered[i].begin(), offered[i].end());
        if (auto q = try_plan(trial); q) {
          best = std::move(q).value();
          chosen = std::move(trial);
          ack.accepted[i] = true;
        }
      }
    }
  }
  const bool any = std::find(ack.accepted.begin(), ack.accepted.end(), true) != ack.accepted.end();
  if (any) {
    obligations_ = chosen;
    plan_.clear();
    for (StateId s : best->path) plan_.push_back(world_.label(s));
    plan_start_ = obs.tick;
  }
  AgentReport rep{AgentReport::Kind::Replan, any, to_string(terms_formula(obligations_)), {}};
  for (const Request& r : msg.requests) rep.requests.push_back(r.formula);
  out.reports.push_back(std::move(rep));
  answered_[{msg.sender, msg.seq}] = ack;
  out.outbox.push_back(std::move(ack));
}

Decision HeavyAgent::step(const Observation& obs) {
  Decision out;
  out.tick = obs.tick;
  if (history_.size() <= static_cast<std::size_t>(obs.tick)) history_.resize(static_cast<std::size_t>(obs.tick) + 1, obs.cell);
  history_[static_cast<std::size_t>(obs.tick)] = obs.cell;
  if (!started_) start(obs, out);

  for (const RadioMessage& msg : obs.inbox) {
    if (msg.recipient != name_ || msg.sender != agile_) continue;  // the protocol goes through R0
    if (msg.kind == MessageKind::Ack) {
      if (msg.ack_seq == bundle_seq_ && bundle_seq_ != 0) bundle_acked_ = true;
    } else if (auto it = answered_.find({msg.sender, msg.seq}); it != answered_.end()) {
      out.outbox.push_back(it->second);  // duplicate delivery: answer again, apply nothing
    } else {
      on_delivery(msg, obs, out);
    }
  }
  // Hand our requests (possibly none: R0 must still learn it can move on) to R0 while in range.
  const bool agile_linked = !agile_.empty() && std::find(obs.linked.begin(), obs.linked.end(), agile_) != obs.linked.end();
  if (agile_linked && !bundle_acked_) {
    if (bundle_seq_ == 0) bundle_seq_ = next_seq_++;
    out.outbox.push_back({name_, agile_, bundle_seq_, MessageKind::Requests, outgoing_, 0, {}});
  }
  out.next = solved_ ? planned(obs.tick + 1) : obs.cell;
  return out;
}

}  // namespace mitl
