#pragma once
/// \file heavy_agent.hpp
/// A heavy-duty robot (Alg. 2 of the paper): decomposes its mission at tick 0, follows a run
/// of its independent task inside its region, hands its requests to the agile robot when it
/// is in range, and replans when requests are delivered (Sec. IV-4): a request is accepted only
/// if its whole window, the recorded past included, will hold (replan.hpp), and the reply says
/// per request what became of it.
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mitl/agents/shared_knowledge.hpp"
#include "mitl/model/timed_path.hpp"
#include "mitl/runtime/promising_agent.hpp"
#include "mitl/exchange/decompose.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/model/wts.hpp"
#include "mitl/planning/replan.hpp"

namespace mitl {

/// The online tasks `scenario` gives `robot`, arrival order.
std::vector<TaskSpec> tasks_of(const Scenario& scenario, const std::string& robot);

class HeavyAgent : public PromisingAgent {
 public:
  /// The agent of `robot` with mission `mission`, knowing what `shared` holds (shared with the
  /// other agents of the process). Throws InvalidArgument when `robot` is not a heavy robot of
  /// the scenario; its first step throws InvalidArgument when the mission does not analyze
  /// (callers validate missions first, e.g. with `mitl check`).
  /// `tasks` are the online tasks the robot is given during the run (its own, arrival order;
  /// docs/design.md "Online tasks"): each is taken up at the first tick at or after its
  /// arrival, and the robot promises nothing past a task's arrival.
  HeavyAgent(std::shared_ptr<const SharedKnowledge> shared, const std::string& robot, std::string mission,
             ScanMethod scan = ScanMethod::Binary, std::vector<TaskSpec> tasks = {});
  /// The same with knowledge of its own: `scenario`'s map and roster, and the mission and
  /// tasks the scenario gives `robot`.
  HeavyAgent(const Scenario& scenario, const std::string& robot, ScanMethod scan = ScanMethod::Binary);

  [[nodiscard]] const std::string& name() const override { return name_; }
  /// Builds the whole-grid WTS its replans plan on (shared with the process's other agents).
  void prepare() override;

  /// The obligations the current run satisfies (ϕi plus accepted requests), absolute time.
  [[nodiscard]] const std::vector<MissionTerm>& obligations() const { return obligations_; }
  /// Requests for others produced by the decomposition.
  [[nodiscard]] const std::vector<Request>& outgoing() const { return outgoing_; }

 private:
  /// Alg. 2 for one observation.
  Decision act(const Observation& obs) override;
  /// To follow its plan while nothing is heard (in pieces of at most 256 moves), unless it still
  /// has to hand its bundle to the agile robot in range.
  void promise(const Observation& obs, Decision& d) const override;
  /// Sets the plan followed from tick `start`, and where its cell changes.
  void set_plan(TimedPath plan, Tick start);
  /// With continual exchange: extends the plan back into the robot's region after its last
  /// window, when it ends outside.
  void return_home();
  void start(const Observation& obs, Decision& out);
  void on_delivery(const RadioMessage& msg, const Observation& obs, Decision& out);
  /// Alg. 1 on an online task (task_intake.hpp): its own part joins the obligations only if
  /// the recorded past and a new plan satisfy everything held and it; its requests for others
  /// go with the next bundle.
  void on_task(const TaskSpec& task, const Observation& obs, Decision& out);
  /// What an update at `obs.tick` starts from: the whole free grid, the past, the obligations.
  [[nodiscard]] UpdateInput update_input(const Observation& obs) const;
  /// Queues a request for the collector: in the bundle not yet handed over, else in the next.
  void queue_request(Request r);
  [[nodiscard]] Cell planned(Tick t) const;

  std::shared_ptr<const SharedKnowledge> shared_;
  const Scenario& sc_;                    ///< shared_->scenario(): no mission but mission_
  std::string name_;
  std::string mission_;
  ScanMethod scan_;
  std::string agile_;                     ///< the collector of its region (agile_plan.hpp), empty if none
  std::vector<std::string> agiles_;       ///< every agile robot: deliveries come from any of them
  bool started_ = false;
  bool solved_ = false;                   ///< false after "no solution": the robot stays put
  std::vector<MissionTerm> obligations_;
  TimedPath plan_;                        ///< plan_[k] is the cell at tick plan_start_ + k
  Tick plan_start_ = 0;
  TimedPath history_;                     ///< own cell at every tick observed so far
  std::vector<Request> outgoing_;          ///< the bundle being handed over (or to be)
  std::vector<Request> pending_;           ///< requests for the bundle after it (online tasks)
  std::vector<TaskSpec> tasks_;            ///< its online tasks, arrival order
  std::size_t next_task_ = 0;              ///< the first not taken up yet
  /// Continual exchange (the scenario has a horizon): a new bundle, possibly empty, each time
  /// its collector comes into range again, so every collect round hears from it.
  bool continual_ = false;
  bool was_linked_ = false;                ///< its collector was in range at the previous tick
  std::uint32_t next_seq_ = 1;
  std::uint32_t bundle_seq_ = 0;          ///< seq of the request bundle for the agile robot
  bool bundle_acked_ = false;
  std::map<std::pair<std::string, std::uint32_t>, RadioMessage> answered_;  ///< deliveries → our Ack
};

}  // namespace mitl
