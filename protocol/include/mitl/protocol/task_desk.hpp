#pragma once
/// \file task_desk.hpp
/// Live task injection over DDS (docs/design.md §3c, "Live tasks"), vendor-neutral like the
/// sessions: operators (`mitl task`) write wire::TaskOrder samples on "mitl/task", and the
/// world's TaskDesk answers on "mitl/task_reply".
///
/// An order counts only with a proof of the run's secret (ProofRole::Operator) over the
/// operator's participant, the robot, the operator's nonce, the nonce of *this* world process
/// (which the operator learns from the desk's Challenge), the order's seq and its formula. So
/// nothing recorded in one run of a secret is taken in another, an order cannot be altered,
/// and it is taken at most once (per operator nonce and seq; a repeat gets the same answer).
/// The desk's replies prove the world the same way (ProofRole::Desk), so an operator is not
/// told "taken" by anyone else. A world without a secret of the run takes no live task.
///
/// What becomes of an order is the world's (World::give_task): the desk only queues proven
/// orders for the loop (take()) and sends the answer it is given (answer()).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/protocol/participant_id.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "mitl/protocol/wire.hpp"

namespace mitl::protocol {

/// The proof context of an order: operator nonce, world nonce, seq (4 bytes, big-endian),
/// formula.
[[nodiscard]] std::vector<std::uint8_t> order_context(const wire::TaskOrder& order);
/// The proof context of a reply: operator nonce (answers), world nonce, seq, outcome, tick,
/// reason.
[[nodiscard]] std::vector<std::uint8_t> reply_context(const wire::TaskReply& reply);

/// What the desk publishes.
class TaskDeskWire {
 public:
  virtual ~TaskDeskWire() = default;
  /// Publishes on "mitl/task_reply". False when the middleware refused.
  virtual bool write_task_reply(const wire::TaskReply& sample) = 0;
};

struct TaskDeskOptions {
  std::vector<std::string> roster;  ///< the run's robots, wire ids by index
  std::optional<RunSecret> secret;  ///< nullopt: every order is refused (no secret, no proof)
  ParticipantId self;               ///< the world's participant (the replies' proof)
  std::vector<std::uint8_t> nonce;  ///< the world's nonce (kNonceBytes)
  std::size_t max_pending = 64;     ///< proven orders waiting for the loop; more are refused
};

/// The world's side. Thread-safe: on_order() from listener threads, take()/answer() from the
/// loop's.
class TaskDesk {
 public:
  /// A proven order, as take() hands it to the loop.
  struct Order {
    std::string robot;
    std::string mission;
    ParticipantId from;
    std::vector<std::uint8_t> nonce;  ///< the operator's
    std::uint32_t seq = 0;
    std::uint16_t robot_id = 0;
  };

  /// Throws InvalidArgument for a nonce that is not kNonceBytes long.
  TaskDesk(TaskDeskOptions options, TaskDeskWire& wire);
  ~TaskDesk();
  TaskDesk(const TaskDesk&) = delete;
  TaskDesk& operator=(const TaskDesk&) = delete;

  /// A sample on "mitl/task" written by participant `writer`. Malformed, unproven, foreign and
  /// stale orders are logged (rate-limited) and get no reply; an ask gets a Challenge.
  void on_order(const ParticipantId& writer, const wire::TaskOrder& order);
  /// The proven orders not handed out yet, in arrival order.
  [[nodiscard]] std::vector<Order> take();
  /// Sends what became of `order`: taken at tick `taken`, or refused for the reason given.
  void answer(const Order& order, const Result<Tick, std::string>& outcome);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// What an operator publishes.
class OperatorWire {
 public:
  virtual ~OperatorWire() = default;
  /// Publishes on "mitl/task". False when the middleware refused.
  virtual bool write_task_order(const wire::TaskOrder& sample) = 0;
};

struct TaskOperatorOptions {
  std::vector<std::string> roster;
  RunSecret secret;                 ///< an operator without the run's secret cannot order
  ParticipantId self;               ///< the operator's participant (the orders' proof)
  std::vector<std::uint8_t> nonce;  ///< the operator's nonce (kNonceBytes)
  std::chrono::milliseconds repeat{200};  ///< how often an unanswered ask or order is sent again
};

/// The operator's side (`mitl task`). give() from one thread; on_reply() from listener threads.
class TaskOperator {
 public:
  TaskOperator(TaskOperatorOptions options, OperatorWire& wire);
  ~TaskOperator();
  TaskOperator(const TaskOperator&) = delete;
  TaskOperator& operator=(const TaskOperator&) = delete;

  /// A sample on "mitl/task_reply" from participant `writer`; only replies that prove the run's
  /// world and answer our nonce count.
  void on_reply(const ParticipantId& writer, const wire::TaskReply& reply);
  /// Gives `mission` to `robot`: asks the world for its nonce, sends the proven order, and waits
  /// for the answer, at most `timeout` in all. The tick the task arrives at, or why not (the
  /// world's reason, or that no world answered).
  Result<Tick, std::string> give(const std::string& robot, const std::string& mission, std::chrono::milliseconds timeout);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mitl::protocol
