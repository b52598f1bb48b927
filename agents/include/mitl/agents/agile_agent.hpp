#pragma once
/// \file agile_agent.hpp
/// The agile robot R0 (Sec. IV-3): sweeps each region in a serpentine until it meets the
/// region's heavy robot, round 1 collecting requests, round 2 delivering them. It keeps every
/// request until acknowledged and never waits forever on a robot that does not answer.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mitl/exchange/sweep.hpp"
#include "mitl/runtime/promising_agent.hpp"

namespace mitl {

class AgileAgent : public PromisingAgent {
 public:
  /// See mitl::kExchangeTimeout and mitl::kMaxSweeps (exchange/sweep.hpp): the bounds the
  /// sweep analysis assumes are the ones this agent keeps.
  static constexpr Tick kExchangeTimeout = mitl::kExchangeTimeout;
  static constexpr int kMaxSweeps = mitl::kMaxSweeps;

  /// Throws InvalidArgument when `robot` is not the agile robot of `scenario`.
  AgileAgent(const Scenario& scenario, const std::string& robot);

  [[nodiscard]] const std::string& name() const override { return name_; }

  [[nodiscard]] int round() const { return round_; }
  [[nodiscard]] bool finished() const { return mode_ == Mode::Done; }

 private:
  enum class Mode { Sweep, Exchange, Done };
  struct InFlight {
    std::uint32_t seq = 0;
    std::vector<Request> requests;
  };

  Decision act(const Observation& obs) override;
  /// The moves its sweep makes while nothing is heard and no message is due, found by running a
  /// copy of itself on the quiet observations (at most 2,048 ticks and 256 moves ahead).
  void promise(const Observation& obs, Decision& d) const override;
  void receive(const Observation& obs, Decision& out);
  void send_deliveries(const Observation& obs, Decision& out);
  [[nodiscard]] bool needs(const std::string& heavy) const;  ///< exchange still due this round
  void next_region(Cell from);
  void start_sweep(Cell from);
  [[nodiscard]] std::string owner(int region) const;

  /// What never changes, shared by the copies promise() runs ahead.
  struct Context {
    Scenario sc;
    const RobotSpec* me = nullptr;     ///< into sc
    std::vector<std::string> owners;   ///< heavy robot of each region, "" if none
  };
  static std::shared_ptr<const Context> make_context(const Scenario& scenario, const std::string& robot);
  std::shared_ptr<const Context> ctx_;
  const Scenario& sc_;                 ///< ctx_->sc
  const RobotSpec* me_ = nullptr;      ///< ctx_->me
  std::string name_;
  int round_ = 1;
  Mode mode_ = Mode::Sweep;
  bool started_ = false;
  int region_ = -1;                       ///< index into sc_.regions being served
  std::vector<bool> visited_;             ///< this round
  std::deque<Cell> route_;
  int sweeps_ = 0;                        ///< sweeps of the current region so far
  Tick exchange_since_ = 0;
  std::map<std::string, std::vector<Request>> carried_;   ///< target → not yet sent
  std::map<std::string, InFlight> in_flight_;             ///< target → sent, not yet acked
  std::set<std::string> collected_;       ///< heavy robots whose bundle we hold
  std::set<std::pair<std::string, std::uint32_t>> seen_;  ///< bundles already stored
  std::uint32_t next_seq_ = 1;
};

}  // namespace mitl
