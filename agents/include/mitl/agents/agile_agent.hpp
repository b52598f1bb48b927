#pragma once
/// \file agile_agent.hpp
/// An agile robot (Sec. IV-3): sweeps each region in a serpentine until it meets the region's
/// heavy robot, round 1 collecting requests, round 2 delivering them. It keeps every request
/// until acknowledged and never waits forever on a robot that does not answer. With several
/// agile robots (agile_plan.hpp) it collects its chain only; under `partition` it then meets
/// the others at the meeting cell and hands each the requests for its chain (relays) before it
/// delivers in its chain; under `staggered` it delivers wherever its requests are due. With
/// `exchange: direct` round 2 goes to the nearest region unless that makes requests due
/// elsewhere late.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mitl/exchange/agile_plan.hpp"
#include "mitl/exchange/sweep.hpp"
#include "mitl/runtime/promising_agent.hpp"

namespace mitl {

class AgileAgent : public PromisingAgent {
 public:
  /// See mitl::kExchangeTimeout and mitl::kMaxSweeps (exchange/sweep.hpp): the bounds the
  /// sweep analysis assumes are the ones this agent keeps.
  static constexpr Tick kExchangeTimeout = mitl::kExchangeTimeout;
  static constexpr int kMaxSweeps = mitl::kMaxSweeps;

  /// Throws InvalidArgument when `robot` is not an agile robot of `scenario`.
  AgileAgent(const Scenario& scenario, const std::string& robot);

  [[nodiscard]] const std::string& name() const override { return name_; }

  [[nodiscard]] int round() const { return round_; }
  [[nodiscard]] bool finished() const { return mode_ == Mode::Done; }

 private:
  enum class Mode { Sweep, Exchange, Meet, Done };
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
  /// `bundle` as a Requests message from this robot to `recipient`.
  [[nodiscard]] RadioMessage requests_to(const std::string& recipient, const InFlight& bundle) const;
  [[nodiscard]] bool needs(const std::string& heavy) const;  ///< exchange still due this round
  void next_region(Cell from);
  /// With a horizon not yet reached: another collect round follows the delivery round.
  [[nodiscard]] bool continues() const;
  /// A new collect round over the chain (continual exchange).
  void begin_round1();
  /// Round 2 from `from`: the regions it delivers to count as unvisited.
  void begin_round2();
  /// At or on the way to the meeting cell: relays to the agile robots in range, and whether it
  /// may leave (every relay heard and acknowledged, or leave_by reached).
  [[nodiscard]] bool meet(const Observation& obs, Decision& out);
  /// The next region of round 2 under exchange: direct: the nearest, unless serving it first
  /// would make requests due elsewhere late that are still in time now (the earliest of those).
  [[nodiscard]] int most_urgent_region(Cell from) const;
  /// With several agile robots, in round 2: marks unvisited again (once each) the regions this
  /// robot delivers to that `requests`, collected late, are for.
  void reopen_for(const std::vector<Request>& requests);
  /// Stores requests carried for their targets (and when the first of them is due).
  void carry(const std::vector<Request>& requests);
  void start_sweep(Cell from);
  [[nodiscard]] std::string owner(int region) const;

  /// What never changes, shared by the copies promise() runs ahead.
  struct Context {
    Scenario sc;
    const RobotSpec* me = nullptr;     ///< into sc
    std::vector<std::string> owners;   ///< heavy robot of each region, "" if none
    AgilePlan plan;
    std::vector<bool> chain;           ///< regions it collects from
    std::vector<bool> deliver;         ///< regions it delivers to
    std::vector<std::string> others;   ///< the other agile robots, file order
    /// Heavy robot -> the agile robot that delivers to it after a meeting (partition).
    std::map<std::string, std::string> deliverer;
  };
  static std::shared_ptr<const Context> make_context(const Scenario& scenario, const std::string& robot);
  std::shared_ptr<const Context> ctx_;
  const Scenario& sc_;                 ///< ctx_->sc
  const RobotSpec* me_ = nullptr;      ///< ctx_->me
  std::string name_;
  int round_ = 1;
  Mode mode_ = Mode::Sweep;
  bool started_ = false;
  Tick now_ = 0;                          ///< tick of the observation being acted on
  int region_ = -1;                       ///< index into sc_.regions being served
  std::vector<bool> visited_;             ///< this round
  std::vector<bool> reopened_;            ///< round 2: regions visited again for a late bundle
  std::deque<Cell> route_;
  int sweeps_ = 0;                        ///< sweeps of the current region so far
  Tick exchange_since_ = 0;
  std::map<std::string, std::vector<Request>> carried_;   ///< target → not yet sent
  std::map<std::string, InFlight> in_flight_;             ///< target → sent, not yet acked
  std::set<std::string> collected_;       ///< heavy robots whose bundle we hold
  std::set<std::pair<std::string, std::uint32_t>> seen_;  ///< bundles already stored
  std::map<std::string, Tick> due_;       ///< target → the earliest tick one of its requests needs
  std::map<std::string, InFlight> relays_;  ///< other agile robot → relay sent, not yet acked
  std::set<std::string> relay_acked_;     ///< other agile robots that acknowledged our relay
  /// Other agile robot -> the meeting (0-based) its latest relay we hold is for: the one under
  /// way, or, for a relay heard while delivering (its sender already at the next meeting of a
  /// continual exchange), the next one.
  std::map<std::string, int> relay_heard_;
  int meeting_ = 0;                       ///< the meeting of this round pair (continual: one per pair)
  std::uint32_t next_seq_ = 1;
};

}  // namespace mitl
