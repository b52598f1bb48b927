#pragma once
/// \file agile_agent.hpp
/// The agile robot R0 (Sec. IV-3): sweeps each region in a serpentine until it meets the
/// region's heavy robot, round 1 collecting requests, round 2 delivering them. It keeps every
/// request until acknowledged and never waits forever on a robot that does not answer.
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mitl/exchange/sweep.hpp"
#include "mitl/runtime/agent.hpp"

namespace mitl {

class AgileAgent : public Agent {
 public:
  /// See mitl::kExchangeTimeout and mitl::kMaxSweeps (exchange/sweep.hpp): the bounds the
  /// sweep analysis assumes are the ones this agent keeps.
  static constexpr Tick kExchangeTimeout = mitl::kExchangeTimeout;
  static constexpr int kMaxSweeps = mitl::kMaxSweeps;

  /// Throws InvalidArgument when `robot` is not the agile robot of `scenario`.
  AgileAgent(const Scenario& scenario, const std::string& robot);

  Decision step(const Observation& obs) override;
  [[nodiscard]] const std::string& name() const override { return name_; }

  [[nodiscard]] int round() const { return round_; }
  [[nodiscard]] bool finished() const { return mode_ == Mode::Done; }

 private:
  enum class Mode { Sweep, Exchange, Done };
  struct InFlight {
    std::uint32_t seq = 0;
    std::vector<Request> requests;
  };

  void receive(const Observation& obs, Decision& out);
  void send_deliveries(const Observation& obs, Decision& out);
  [[nodiscard]] bool needs(const std::string& heavy) const;  ///< exchange still due this round
  void next_region(Cell from);
  void start_sweep(Cell from);
  [[nodiscard]] std::string owner(int region) const;

  Scenario sc_;
  std::string name_;
  const RobotSpec* me_ = nullptr;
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
