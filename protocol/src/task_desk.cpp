// Live task injection: the world's desk and the operator (task_desk.hpp).
#include "mitl/protocol/task_desk.hpp"

#include <algorithm>
#include <deque>
#include <set>

#include "mitl/base/error.hpp"
#include "mitl/protocol/log.hpp"
#include "mitl/protocol/run_proof.hpp"
#include "mitl/protocol/wire_limits.hpp"

namespace mitl::protocol {
namespace {

using Clock = std::chrono::steady_clock;
using wire::TaskOutcome;

void append_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void append_text(std::vector<std::uint8_t>& out, const std::string& s) {
  append_u32(out, static_cast<std::uint32_t>(s.size()));  // length first: no two splits alike
  out.insert(out.end(), s.begin(), s.end());
}

}  // namespace

std::vector<std::uint8_t> order_context(const wire::TaskOrder& o) {
  std::vector<std::uint8_t> c = joined(o.nonce, o.answers);
  append_u32(c, o.seq);
  append_text(c, o.mission);
  return c;
}

std::vector<std::uint8_t> reply_context(const wire::TaskReply& r) {
  std::vector<std::uint8_t> c = joined(r.answers, r.nonce);
  append_u32(c, r.seq);
  c.push_back(r.outcome);
  append_u32(c, r.tick);
  append_text(c, r.reason);
  return c;
}

// ---- the desk ----

struct TaskDesk::State {
  TaskDeskOptions options;
  TaskDeskWire& wire;
  std::uint64_t tag = 0;
  std::mutex mutex;
  std::deque<Order> pending;
  /// Every order queued or answered, by (operator participant, nonce, seq): taken at most once.
  std::set<std::tuple<ParticipantId, std::vector<std::uint8_t>, std::uint32_t>> seen;
  /// The answers sent, for repeats of an answered order.
  std::map<std::tuple<ParticipantId, std::vector<std::uint8_t>, std::uint32_t>, wire::TaskReply> answered;
  Clock::time_point window{};  ///< challenges: at most kChallengesPerSecond a second
  int challenges = 0;
  static constexpr int kChallengesPerSecond = 50;

  State(TaskDeskOptions o, TaskDeskWire& w) : options(std::move(o)), wire(w) {
    if (options.nonce.size() != kNonceBytes) throw InvalidArgument("task desk: the world's nonce must be 16 bytes");
    if (options.secret) tag = run_tag(*options.secret);
  }

  wire::TaskReply reply(const ParticipantId& /*to*/, const wire::TaskOrder& o, TaskOutcome outcome, Tick tick,
                        std::string reason) const {
    wire::TaskReply r;
    r.run_id = tag;
    r.robot = o.robot;
    r.seq = o.seq;
    r.outcome = static_cast<std::uint8_t>(outcome);
    r.tick = static_cast<std::uint32_t>(std::clamp<Tick>(tick, 0, 0xFFFFFFFF));
    if (reason.size() > kMaxDetailBytes) reason.resize(kMaxDetailBytes);
    r.reason = std::move(reason);
    r.nonce = options.nonce;
    r.answers = o.nonce;
    if (options.secret) r.proof = run_proof(*options.secret, ProofRole::Desk, options.self, r.robot, reply_context(r));
    return r;
  }

  void reject(const ParticipantId& writer, const std::string& why) const {
    log_limited("task-" + writer.hex(), "ignored task order on mitl/task from participant " + writer.hex() + ": " + why);
  }
};

TaskDesk::TaskDesk(TaskDeskOptions options, TaskDeskWire& wire) : state_(std::make_unique<State>(std::move(options), wire)) {}
TaskDesk::~TaskDesk() = default;

void TaskDesk::on_order(const ParticipantId& writer, const wire::TaskOrder& o) {
  State& m = *state_;
  if (!m.options.secret) return m.reject(writer, "this world was started without the run's secret: it takes no tasks");
  if (o.run_id != m.tag) return m.reject(writer, "another run's tag");
  if (o.robot >= m.options.roster.size()) return m.reject(writer, "robot id " + std::to_string(o.robot) + " is not in the roster");
  if (o.nonce.size() != kNonceBytes || (!o.answers.empty() && o.answers.size() != kNonceBytes) ||
      o.proof.size() > kMaxProofBytes || o.mission.size() > kMaxFormulaBytes || o.mission.find('\0') != std::string::npos || o.seq == 0)
    return m.reject(writer, "malformed (nonce, answers, proof, seq or formula out of bounds)");
  std::optional<wire::TaskReply> out;
  {
    std::lock_guard lock(m.mutex);
    if (o.answers.empty()) {
      // An ask: our nonce, for the proof. Bounded, so that a flood of asks is not a flood of
      // replies.
      const auto now = Clock::now();
      if (now - m.window >= std::chrono::seconds(1)) {
        m.window = now;
        m.challenges = 0;
      }
      if (++m.challenges > State::kChallengesPerSecond) return m.reject(writer, "too many asks");
      out = m.reply(writer, o, TaskOutcome::Challenge, 0, "");
    } else if (o.answers != m.options.nonce) {
      return m.reject(writer, "it answers another world's nonce");
    } else if (!run_proof_holds(o.proof, *m.options.secret, ProofRole::Operator, writer, o.robot, order_context(o))) {
      return m.reject(writer, "it does not prove the run's secret");
    } else {
      const auto key = std::make_tuple(writer, o.nonce, o.seq);
      if (auto a = m.answered.find(key); a != m.answered.end()) {
        out = a->second;  // a repeat of an answered order: the same answer
      } else if (m.seen.count(key)) {
        return;  // queued already; the answer follows
      } else if (m.pending.size() >= m.options.max_pending) {
        out = m.reply(writer, o, TaskOutcome::Refused, 0, "the world has " + std::to_string(m.pending.size()) + " orders waiting; try again");
      } else {
        m.seen.insert(key);
        m.pending.push_back(Order{m.options.roster[o.robot], o.mission, writer, o.nonce, o.seq, o.robot});
        log_line("task order " + std::to_string(o.seq) + " from participant " + writer.hex() + " for " +
                 m.options.roster[o.robot] + ": " + o.mission);
      }
    }
  }
  if (out && !m.wire.write_task_reply(*out)) log_line("could not publish a task reply");
}

std::vector<TaskDesk::Order> TaskDesk::take() {
  std::lock_guard lock(state_->mutex);
  std::vector<Order> out(state_->pending.begin(), state_->pending.end());
  state_->pending.clear();
  return out;
}

void TaskDesk::answer(const Order& order, const Result<Tick, std::string>& outcome) {
  State& m = *state_;
  wire::TaskOrder o;
  o.robot = order.robot_id;
  o.seq = order.seq;
  o.nonce = order.nonce;
  const wire::TaskReply r = outcome.ok() ? m.reply(order.from, o, TaskOutcome::Taken, outcome.value(), "")
                                         : m.reply(order.from, o, TaskOutcome::Refused, 0, outcome.error());
  {
    std::lock_guard lock(m.mutex);
    m.answered[std::make_tuple(order.from, order.nonce, order.seq)] = r;
  }
  log_line("task order " + std::to_string(order.seq) + " for " + order.robot + ": " +
           (outcome.ok() ? "taken at tick " + std::to_string(outcome.value()) : "refused: " + outcome.error()));
  if (!m.wire.write_task_reply(r)) log_line("could not publish a task reply");
}

// ---- the operator ----

struct TaskOperator::State {
  TaskOperatorOptions options;
  OperatorWire& wire;
  std::uint64_t tag;
  std::mutex mutex;
  std::condition_variable cv;
  std::uint32_t seq = 0;  ///< the order under way
  std::uint16_t robot = 0;
  std::optional<std::pair<ParticipantId, std::vector<std::uint8_t>>> world;  ///< who challenged, its nonce
  std::optional<wire::TaskReply> answer;

  State(TaskOperatorOptions o, OperatorWire& w) : options(std::move(o)), wire(w), tag(run_tag(options.secret)) {
    if (options.nonce.size() != kNonceBytes) throw InvalidArgument("task operator: the nonce must be 16 bytes");
  }
};

TaskOperator::TaskOperator(TaskOperatorOptions options, OperatorWire& wire)
    : state_(std::make_unique<State>(std::move(options), wire)) {}
TaskOperator::~TaskOperator() = default;

void TaskOperator::on_reply(const ParticipantId& writer, const wire::TaskReply& r) {
  State& m = *state_;
  std::lock_guard lock(m.mutex);
  if (m.seq == 0 || r.seq != m.seq || r.robot != m.robot || r.run_id != m.tag || r.answers != m.options.nonce ||
      r.nonce.size() != kNonceBytes || r.outcome > static_cast<std::uint8_t>(TaskOutcome::Refused))
    return;  // another operator's, another order's, or garbage
  if (!run_proof_holds(r.proof, m.options.secret, ProofRole::Desk, writer, r.robot, reply_context(r))) {
    log_limited("task-reply-proof", "ignored task reply from participant " + writer.hex() + ": it does not prove the run's world");
    return;
  }
  if (r.outcome == static_cast<std::uint8_t>(TaskOutcome::Challenge)) {
    if (!m.world) m.world = std::make_pair(writer, r.nonce);
  } else if (m.world && writer == m.world->first && r.nonce == m.world->second) {
    m.answer = r;
  }
  m.cv.notify_all();
}

Result<Tick, std::string> TaskOperator::give(const std::string& robot, const std::string& mission,
                                             std::chrono::milliseconds timeout) {
  using R = Result<Tick, std::string>;
  State& m = *state_;
  const auto it = std::find(m.options.roster.begin(), m.options.roster.end(), robot);
  if (it == m.options.roster.end()) return R::failure("unknown robot '" + robot + "'");
  if (mission.size() > kMaxFormulaBytes) return R::failure("the formula is longer than " + std::to_string(kMaxFormulaBytes) + " bytes");
  wire::TaskOrder o;
  o.run_id = m.tag;
  o.robot = static_cast<std::uint16_t>(it - m.options.roster.begin());
  o.mission = mission;
  o.nonce = m.options.nonce;
  {
    std::lock_guard lock(m.mutex);
    o.seq = ++m.seq;
    m.robot = o.robot;
    m.world.reset();
    m.answer.reset();
  }
  const auto deadline = Clock::now() + timeout;
  std::unique_lock lock(m.mutex);
  while (Clock::now() < deadline) {
    wire::TaskOrder send = o;
    if (m.world) {
      send.answers = m.world->second;
      send.proof = run_proof(m.options.secret, ProofRole::Operator, m.options.self, send.robot, order_context(send));
    }
    lock.unlock();
    (void)m.wire.write_task_order(send);
    lock.lock();
    const bool asked = !m.world;
    m.cv.wait_until(lock, std::min(deadline, Clock::now() + m.options.repeat),
                    [&] { return m.answer.has_value() || (asked && m.world.has_value()); });
    if (m.answer) {
      const wire::TaskReply r = *m.answer;
      if (r.outcome == static_cast<std::uint8_t>(TaskOutcome::Taken)) return static_cast<Tick>(r.tick);
      return R::failure(r.reason.empty() ? std::string("refused") : r.reason);
    }
  }
  return R::failure(m.world ? "the world did not answer the order within " + std::to_string(timeout.count()) + " ms"
                            : "no world of this run answered within " + std::to_string(timeout.count()) + " ms");
}

}  // namespace mitl::protocol
