#include "mitl/agents/heavy_agent.hpp"

#include <algorithm>

#include "mitl/exchange/sweep.hpp"
#include "mitl/exchange/task_intake.hpp"
#include "mitl/planning/replan.hpp"
#include "mitl/planning/synth.hpp"

namespace mitl {
namespace {

AgentReport no_solution(std::string why) {
  AgentReport rep;
  rep.kind = AgentReport::Kind::NoSolution;
  rep.mission = std::move(why);
  return rep;
}

}  // namespace

namespace {

const std::string& mission_of(const Scenario& sc, const std::string& robot) {
  const RobotSpec* me = sc.robot(robot);
  if (!me) throw InvalidArgument("HeavyAgent: " + robot + " is not a heavy robot");
  return me->mission;
}

}  // namespace

std::vector<TaskSpec> tasks_of(const Scenario& scenario, const std::string& robot) {
  std::vector<TaskSpec> out;
  for (const TaskSpec& t : scenario.tasks)
    if (t.robot == robot) out.push_back(t);
  return out;
}

HeavyAgent::HeavyAgent(std::shared_ptr<const SharedKnowledge> shared, const std::string& robot, std::string mission,
                       ScanMethod scan, std::vector<TaskSpec> tasks)
    : shared_(std::move(shared)),
      sc_(shared_->scenario()),
      name_(robot),
      mission_(std::move(mission)),
      scan_(scan),
      tasks_(std::move(tasks)) {
  for (const TaskSpec& t : tasks_)
    if (t.robot != robot) throw InvalidArgument("HeavyAgent: a task of " + t.robot + " given to " + robot);
  std::stable_sort(tasks_.begin(), tasks_.end(), [](const TaskSpec& a, const TaskSpec& b) { return a.at < b.at; });
  continual_ = sc_.horizon.has_value();
  const RobotSpec* me = sc_.robot(robot);
  if (!me || me->kind != RobotKind::Heavy) throw InvalidArgument("HeavyAgent: " + robot + " is not a heavy robot");
  // Its bundle goes to the collector of its region (agile_plan.hpp: every robot derives the same
  // plan from the scenario); deliveries are taken from any agile robot.
  if (const AgilePlan* plan = shared_->agile_plan()) {
    for (std::size_t i = 0; i < sc_.regions.size(); ++i)
      if (sc_.regions[i].name == me->region) agile_ = plan->collector[i];
    for (const RobotSpec* a : sc_.agiles()) agiles_.push_back(a->name);
  }
  set_plan(TimedPath{me->start}, 0);
}

HeavyAgent::HeavyAgent(const Scenario& scenario, const std::string& robot, ScanMethod scan)
    : HeavyAgent(std::make_shared<const SharedKnowledge>(scenario), robot, mission_of(scenario, robot), scan,
                 tasks_of(scenario, robot)) {}

void HeavyAgent::set_plan(TimedPath plan, Tick start) {
  // Held as its changes: a plan spans the run's horizon but moves once per step at most.
  plan_ = std::move(plan);
  plan_start_ = start;
  if (continual_) return_home();
}

void HeavyAgent::return_home() {
  // Continual exchange: the collector looks for the robot in its region, round after round.
  // A run that ends elsewhere (a request or task asked for a cell outside) goes back once
  // every obligation's window is over; with an unbounded window nothing is free to move.
  Tick last = plan_start_;
  for (const MissionTerm& t : obligations_) {
    if (t.interval.unbounded()) return;
    last = std::max(last, t.hi);
  }
  const RobotSpec& me = *sc_.robot(name_);
  const Region& home = *sc_.region(me.region);
  const Cell end = plan_.back();
  if (home.contains(end)) return;
  const std::vector<int> dist = free_distances(sc_.grid, end);
  std::optional<Cell> target;
  int best = -1;
  for (int r = home.row_lo; r <= home.row_hi; ++r)
    for (int c = home.col_lo; c <= home.col_hi; ++c) {
      const int d = dist[static_cast<std::size_t>(sc_.grid.index(Cell{r, c}))];
      if (d >= 0 && (best < 0 || d < best)) {
        best = d;
        target = Cell{r, c};
      }
    }
  if (!target) return;  // its region cannot be reached from there
  const Tick step = me.step_ticks;
  // The first move lands on a step boundary after both the plan's end and the last window.
  Tick t = std::max(last, plan_start_ + plan_.ticks() - 1) + 1;
  t = (t + step - 1) / step * step;
  for (const Cell& c : travel(sc_.grid, end, *target, false)) {
    plan_.append(t - plan_start_, c);
    t += step;
  }
}

Cell HeavyAgent::planned(Tick t) const {
  const Tick k = t - plan_start_;
  if (k <= 0) return plan_.front();
  if (k >= static_cast<Tick>(plan_.size())) return plan_.back();
  return plan_[static_cast<std::size_t>(k)];
}

void HeavyAgent::start(const Observation& obs, Decision& out) {
  started_ = true;
  if (mission_.empty()) {
    solved_ = true;
    return;
  }
  auto mission = analyze_mission(sc_, name_, mission_, true);
  if (!mission) throw InvalidArgument("HeavyAgent: mission of " + name_ + " is invalid: " + mission.error().format());
  auto dec = decompose(sc_, mission.value(), scan_);
  if (!dec) {
    std::string conflict;
    for (const auto& c : dec.error().conflict) conflict += (conflict.empty() ? "" : " & ") + c;
    if (dec.error().out_of_budget) conflict = "unknown: " + dec.error().reason;
    out.reports.push_back(no_solution(conflict));
    return;
  }
  // The Monitor vouches for the run before the robot follows it (history is only tick 0).
  // Held as its changes once: the run spans the whole horizon but moves once per step at most.
  TimedPath plan(dec->path);
  if (!run_satisfies(sc_, name_, plan, dec->independent)) {
    out.reports.push_back(no_solution("unknown: the planned run failed the monitor check"));
    return;
  }
  solved_ = true;
  obligations_ = dec->independent;
  set_plan(std::move(plan), obs.tick);
  for (const auto& [target, terms] : dec->requests)
    outgoing_.push_back({name_, target, to_string(terms_formula(terms))});
  AgentReport rep;
  rep.kind = AgentReport::Kind::Plan;
  rep.accepted = true;
  rep.mission = to_string(independent_formula(dec.value()));
  out.reports.push_back(std::move(rep));
}

void HeavyAgent::prepare() { (void)shared_->grid_wts(sc_.robot(name_)->step_ticks); }

UpdateInput HeavyAgent::update_input(const Observation& obs) const {
  UpdateInput in;
  in.scenario = &sc_;
  in.robot = name_;
  // The whole free grid, not the region: a replan may have to leave it.
  in.wts = &shared_->grid_wts(sc_.robot(name_)->step_ticks);
  in.now = obs.tick;
  in.history = &history_;
  in.held = obligations_;
  return in;
}

void HeavyAgent::queue_request(Request r) {
  // A bundle already handed over (or on its way) is not changed under its seq: the agile robot
  // keeps the first copy of each (sender, seq). What comes later waits for the next one.
  if (bundle_seq_ == 0) outgoing_.push_back(std::move(r));
  else pending_.push_back(std::move(r));
}

void HeavyAgent::on_task(const TaskSpec& task, const Observation& obs, Decision& out) {
  auto m = analyze_mission(sc_, name_, task.mission, false);
  if (!m) {
    // The world checks a live task before it hands it over, and a scenario's tasks are checked
    // before a run starts; one that still does not analyze here is refused, not fatal.
    AgentReport rep;
    rep.kind = AgentReport::Kind::Task;
    rep.accepted = false;
    rep.requests.push_back(task.mission);
    rep.outcomes.push_back(RequestOutcome{false, RejectReason::OutsideFragment, m.error().message});
    rep.mission = to_string(terms_formula(obligations_));
    out.reports.push_back(std::move(rep));
    return;
  }
  UpdateInput in = update_input(obs);
  const TaskSplit split = split_task(m.value(), in, scan_);
  RequestOutcome own{true, RejectReason::None, ""};
  if (!solved_) {
    own = RequestOutcome{false, RejectReason::Conflict, "the robot's own task has no solution"};
  } else if (!split.own.empty()) {
    in.offered = {split.own};
    in.refused = {std::nullopt};
    const UpdateResult res = update_plan(in);
    own = res.outcomes.at(0);
    if (own.accepted) {
      obligations_ = res.obligations;
      if (res.plan) set_plan(res.plan->path, obs.tick);
    }
  }
  AgentReport rep;
  rep.kind = AgentReport::Kind::Task;
  rep.accepted = own.accepted;
  rep.requests.push_back(task.mission);
  rep.outcomes.push_back(own);
  auto produce = [&](const std::map<std::string, std::vector<MissionTerm>>& by_target) {
    for (const auto& [target, terms] : by_target) {
      Request r{name_, target, to_string(terms_formula(terms))};
      rep.requests.push_back(r.formula);
      rep.outcomes.push_back(RequestOutcome{true, RejectReason::None, "handed on for " + target});
      queue_request(std::move(r));
    }
  };
  produce(split.requests);
  if (own.accepted) produce(split.meet_requests);
  rep.mission = to_string(terms_formula(obligations_));
  out.reports.push_back(std::move(rep));
}

void HeavyAgent::on_delivery(const RadioMessage& msg, const Observation& obs, Decision& out) {
  RadioMessage ack = ack_for(msg, name_, next_seq_++);
  ack.accepted.assign(msg.requests.size(), false);

  // Parse what we can; a request that is not for us or not in the fragment is refused as such.
  UpdateInput in = update_input(obs);
  in.offered.resize(msg.requests.size());
  in.refused.resize(msg.requests.size());
  for (std::size_t i = 0; i < msg.requests.size(); ++i) {
    const Request& r = msg.requests[i];
    if (r.target != name_) {
      in.refused[i] = RequestOutcome{false, RejectReason::NotForMe, "addressed to " + r.target};
      continue;
    }
    auto m = analyze_mission(sc_, name_, r.formula, false);
    if (!m) {
      in.refused[i] = RequestOutcome{false, RejectReason::OutsideFragment, m.error().message};
      continue;
    }
    const bool own = std::all_of(m->terms.begin(), m->terms.end(), [](const MissionTerm& t) { return t.cls == TermClass::Own; });
    if (!own) {
      in.refused[i] = RequestOutcome{false, RejectReason::OutsideFragment, "a request must constrain only " + name_};
      continue;
    }
    in.offered[i] = m->terms;
  }
  if (!solved_) {  // no run to build on: every request that got this far is refused
    for (std::size_t i = 0; i < in.refused.size(); ++i)
      if (!in.refused[i]) in.refused[i] = RequestOutcome{false, RejectReason::Conflict, "the robot's own task has no solution"};
  }
  const UpdateResult res = update_plan(in);
  bool any = false;
  for (std::size_t i = 0; i < res.outcomes.size(); ++i) {
    ack.accepted[i] = res.outcomes[i].accepted;
    any = any || res.outcomes[i].accepted;
  }
  if (solved_) obligations_ = res.obligations;
  if (res.plan) set_plan(res.plan->path, obs.tick);
  AgentReport rep;
  rep.kind = AgentReport::Kind::Replan;
  rep.accepted = any;
  rep.mission = to_string(terms_formula(obligations_));
  for (const Request& r : msg.requests) rep.requests.push_back(r.formula);
  rep.outcomes = res.outcomes;
  out.reports.push_back(std::move(rep));
  answered_[{msg.sender, msg.seq}] = ack;
  out.outbox.push_back(std::move(ack));
}

void HeavyAgent::promise(const Observation& obs, Decision& d) const {
  // A quiet tick has an empty inbox, so only the bundle for an agile robot in range would be sent.
  const bool agile_linked = !agile_.empty() && std::find(obs.linked.begin(), obs.linked.end(), agile_) != obs.linked.end();
  if (!started_ || (agile_linked && (!bundle_acked_ || !pending_.empty()))) return;
  d.quiet_until = kPromiseForever;
  // Nothing is promised past the next task's arrival: the robot must be asked then.
  if (next_task_ < tasks_.size()) {
    d.quiet_until = tasks_[next_task_].at - 1;
    if (d.quiet_until <= d.tick) {
      d.quiet_until = 0;
      return;
    }
  }
  if (!solved_) return;  // it stays where it is
  // The decision at tick t is planned(t + 1): it changes at t = plan_start_ + k - 1 for each
  // change k of the plan. A long plan is promised in pieces, so a decision stays small.
  constexpr std::size_t kMaxMoves = 256;
  const auto& changes = plan_.changes();
  const Tick after = std::max<Tick>(0, d.tick + 1 - plan_start_);
  auto k = std::upper_bound(changes.begin(), changes.end(), after,
                            [](Tick t, const TimedPath::Change& c) { return t < c.tick; });
  for (; k != changes.end(); ++k) {
    const Tick t = plan_start_ + k->tick - 1;
    if (t > d.quiet_until) break;
    if (d.moves.size() == kMaxMoves) {
      d.quiet_until = t - 1;
      break;
    }
    d.moves.push_back({t, k->cell});
  }
}

Decision HeavyAgent::act(const Observation& obs) {
  Decision out;
  out.tick = obs.tick;
  // Ticks arrive in order, skipped ones stepped through (PromisingAgent), so the history grows
  // by one tick per call.
  if (obs.tick >= history_.ticks()) history_.append(obs.tick, obs.cell);
  if (!started_) start(obs, out);

  for (const RadioMessage& msg : obs.inbox) {
    // The protocol goes through the agile robots: heavy robots do not talk to each other.
    if (msg.recipient != name_ || std::find(agiles_.begin(), agiles_.end(), msg.sender) == agiles_.end()) continue;
    if (msg.kind == MessageKind::Ack) {
      if (msg.sender == agile_ && msg.ack_seq == bundle_seq_ && bundle_seq_ != 0) bundle_acked_ = true;
    } else if (auto it = answered_.find({msg.sender, msg.seq}); it != answered_.end()) {
      out.outbox.push_back(it->second);  // duplicate delivery: answer again, apply nothing
    } else {
      on_delivery(msg, obs, out);
    }
  }
  // Tasks an operator gave it now (World::give_task) join its list after every task of this
  // arrival or earlier, where the world keeps them too: the same order as in a scenario that
  // has them (mitl sim --tasks-from).
  for (const std::string& mission : obs.tasks) {
    TaskSpec t;
    t.at = obs.tick;
    t.robot = name_;
    t.mission = mission;
    t.index = tasks_.size();
    const auto place = std::upper_bound(tasks_.begin() + static_cast<std::ptrdiff_t>(next_task_), tasks_.end(), obs.tick,
                                        [](Tick at, const TaskSpec& s) { return at < s.at; });
    tasks_.insert(place, std::move(t));
  }
  while (next_task_ < tasks_.size() && tasks_[next_task_].at <= obs.tick) on_task(tasks_[next_task_++], obs, out);
  // Hand our requests (possibly none: the collector must still learn it can move on) to the
  // collector of our region while in range; requests queued after a bundle was handed over
  // make the next bundle.
  const bool agile_linked = !agile_.empty() && std::find(obs.linked.begin(), obs.linked.end(), agile_) != obs.linked.end();
  const bool again = continual_ && !was_linked_;  // a new visit of the collector
  was_linked_ = agile_linked;
  if (agile_linked && bundle_acked_ && (again || !pending_.empty())) {
    outgoing_ = std::move(pending_);
    pending_.clear();
    bundle_seq_ = 0;
    bundle_acked_ = false;
  }
  if (agile_linked && !bundle_acked_) {
    if (bundle_seq_ == 0) bundle_seq_ = next_seq_++;
    out.outbox.push_back({name_, agile_, bundle_seq_, MessageKind::Requests, outgoing_, 0, {}});
  }
  out.next = solved_ ? planned(obs.tick + 1) : obs.cell;
  return out;
}

}  // namespace mitl
