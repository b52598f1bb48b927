// Live task injection without DDS (mitl/protocol/task_desk.hpp): the world's desk takes an
// operator's order only with a proof of the run's secret over this world's nonce, once, and
// proves its answers; an operator believes only answers that prove the run's world.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "mitl/protocol/run_proof.hpp"
#include "mitl/protocol/task_desk.hpp"

namespace mitl::protocol {
namespace {

using namespace std::chrono_literals;
using wire::TaskOutcome;

const std::vector<std::string> kRoster = {"R0", "R1", "R2"};
const RunSecret kSecret = RunSecret::parse("00112233445566778899aabbccddeeff").value();
const RunSecret kOther = RunSecret::parse("ffeeddccbbaa99887766554433221100").value();
ParticipantId participant(std::uint8_t b) {
  ParticipantId p;
  p.bytes.fill(b);
  return p;
}
const ParticipantId kWorld = participant(1), kOperator = participant(2), kRogue = participant(3);
const std::vector<std::uint8_t> kWorldNonce(16, 0xA1), kOperatorNonce(16, 0xB2);

/// Records the replies; optionally hands each to an operator, as a DDS delivery would.
struct DeskWire final : TaskDeskWire {
  bool write_task_reply(const wire::TaskReply& r) override {
    std::vector<TaskOperator*> to;
    {
      std::lock_guard lock(mutex);
      replies.push_back(r);
      to = operators;
    }
    for (TaskOperator* o : to) o->on_reply(from, r);
    return true;
  }
  std::mutex mutex;
  std::vector<wire::TaskReply> replies;
  std::vector<TaskOperator*> operators;
  ParticipantId from = kWorld;
};

/// Hands every order to a desk, as from participant `from`.
struct OperatorToDesk final : OperatorWire {
  bool write_task_order(const wire::TaskOrder& o) override {
    {
      std::lock_guard lock(mutex);
      orders.push_back(o);
    }
    if (desk) desk->on_order(from, o);
    return true;
  }
  std::mutex mutex;
  std::vector<wire::TaskOrder> orders;
  TaskDesk* desk = nullptr;
  ParticipantId from = kOperator;
};

TaskDeskOptions desk_options(std::optional<RunSecret> secret = kSecret) {
  TaskDeskOptions o;
  o.roster = kRoster;
  o.secret = secret;
  o.self = kWorld;
  o.nonce = kWorldNonce;
  return o;
}

TaskOperatorOptions operator_options(const RunSecret& secret = kSecret, ParticipantId self = kOperator) {
  return TaskOperatorOptions{kRoster, secret, self, kOperatorNonce, 20ms};
}

/// A desk and an operator wired to each other, as over DDS.
struct Wired {
  Wired() {
    ow.desk = &desk;
    dw.operators.push_back(&op);
  }
  DeskWire dw;
  TaskDesk desk{desk_options(), dw};
  OperatorToDesk ow;
  TaskOperator op{operator_options(), ow};
};

/// The loop's side: answers every proven order with tick 42 (or the refusal given).
struct Loop {
  explicit Loop(TaskDesk& d, std::optional<std::string> refuse = std::nullopt) : desk(d) {
    thread = std::thread([this, refuse] {
      while (!stop) {
        for (const TaskDesk::Order& o : desk.take()) {
          taken.push_back(o);
          desk.answer(o, refuse ? Result<Tick, std::string>::failure(*refuse) : Result<Tick, std::string>(Tick{42}));
        }
        std::this_thread::sleep_for(2ms);
      }
    });
  }
  ~Loop() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  TaskDesk& desk;
  std::atomic<bool> stop{false};
  std::vector<TaskDesk::Order> taken;
  std::thread thread;
};

// Rule: an operator with the run's secret asks, proves its order over the world's nonce, and is
// told the tick its task arrives at; the loop sees the order once, with its robot and formula.
TEST(TaskDesk, AProvenOrderIsTakenOnceAndItsTickReported) {
  Wired w;
  auto& [dw, desk, ow, op] = w;
  Tick got = -1;
  {
    Loop loop(desk);
    auto r = op.give("R1", "F[20,22] R1@(1,1)", 2000ms);
    ASSERT_TRUE(r.ok()) << r.error();
    got = r.value();
    std::this_thread::sleep_for(50ms);  // repeats of the order, if any, would be taken again now
    loop.stop = true;
    loop.thread.join();
    ASSERT_EQ(loop.taken.size(), 1u);
    EXPECT_EQ(loop.taken[0].robot, "R1");
    EXPECT_EQ(loop.taken[0].mission, "F[20,22] R1@(1,1)");
  }
  EXPECT_EQ(got, 42);
  // The first order sent only asked (no proof); the proven one answered the world's nonce.
  ASSERT_GE(ow.orders.size(), 2u);
  EXPECT_TRUE(ow.orders.front().answers.empty());
  EXPECT_TRUE(ow.orders.front().proof.empty());
  EXPECT_EQ(ow.orders.back().answers, kWorldNonce);
}

TEST(TaskDesk, TheWorldsRefusalReachesTheOperator) {
  Wired w;
  auto& [dw, desk, ow, op] = w;
  Loop loop(desk, std::string("R1 is no longer in the run"));
  auto r = op.give("R1", "F[20,22] R1@(1,1)", 2000ms);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "R1 is no longer in the run");
}

// Rule: an operator without the run's secret is never taken (its proof fails), nor one whose
// proof covers another participant, nor one answering another world's nonce (an order recorded
// in another run of the secret), nor an altered order; a world without the secret takes none.
TEST(TaskDesk, UnprovenForeignAndReplayedOrdersAreNeverTaken) {
  DeskWire dw;
  TaskDesk desk(desk_options(), dw);
  auto proven = [&](const RunSecret& secret, const ParticipantId& prover, std::vector<std::uint8_t> answers) {
    wire::TaskOrder o;
    o.run_id = run_tag(kSecret);
    o.robot = 1;
    o.seq = 1;
    o.mission = "F[20,22] R1@(1,1)";
    o.nonce = kOperatorNonce;
    o.answers = std::move(answers);
    o.proof = run_proof(secret, ProofRole::Operator, prover, o.robot, order_context(o));
    return o;
  };
  desk.on_order(kRogue, proven(kOther, kRogue, kWorldNonce));           // another secret
  desk.on_order(kRogue, proven(kSecret, kOperator, kWorldNonce));       // another participant's proof
  desk.on_order(kOperator, proven(kSecret, kOperator, std::vector<std::uint8_t>(16, 0x77)));  // another world's nonce
  wire::TaskOrder altered = proven(kSecret, kOperator, kWorldNonce);
  altered.mission = "F[20,22] R1@(2,2)";
  desk.on_order(kOperator, altered);
  wire::TaskOrder tagless = proven(kSecret, kOperator, kWorldNonce);
  tagless.run_id = run_tag(kOther);
  desk.on_order(kOperator, tagless);
  EXPECT_TRUE(desk.take().empty());
  EXPECT_TRUE(dw.replies.empty()) << "an unproven order got an answer";
  // The same order, proven: taken once, however often it is repeated.
  const wire::TaskOrder good = proven(kSecret, kOperator, kWorldNonce);
  desk.on_order(kOperator, good);
  desk.on_order(kOperator, good);
  const auto taken = desk.take();
  ASSERT_EQ(taken.size(), 1u);
  desk.answer(taken[0], Tick{7});
  desk.on_order(kOperator, good);
  EXPECT_TRUE(desk.take().empty());
  ASSERT_EQ(dw.replies.size(), 2u) << "the repeat of an answered order is answered again";
  EXPECT_EQ(dw.replies[0], dw.replies[1]);
  EXPECT_TRUE(run_proof_holds(dw.replies[0].proof, kSecret, ProofRole::Desk, kWorld, 1, reply_context(dw.replies[0])));

  DeskWire dw2;
  TaskDesk blind(desk_options(std::nullopt), dw2);
  blind.on_order(kOperator, good);
  wire::TaskOrder ask = good;
  ask.answers.clear();
  ask.proof.clear();
  blind.on_order(kOperator, ask);
  EXPECT_TRUE(blind.take().empty());
  EXPECT_TRUE(dw2.replies.empty());
}

// Rule: an operator believes only replies that prove the run's world: a rogue's "taken" (no
// secret, or a proof over another participant) changes nothing, and with no world answering the
// operator gives up at its timeout saying so.
TEST(TaskDesk, TheOperatorBelievesOnlyTheRunsWorld) {
  OperatorToDesk ow;  // no desk: nobody answers but the rogue below
  TaskOperator op(operator_options(), ow);
  std::atomic<bool> stop{false};
  std::thread rogue([&] {
    while (!stop) {
      std::vector<wire::TaskOrder> seen;
      {
        std::lock_guard lock(ow.mutex);
        seen = ow.orders;
      }
      for (const wire::TaskOrder& o : seen) {
        for (const auto& [secret, prover] : {std::pair{kOther, kRogue}, std::pair{kSecret, kWorld}}) {
          wire::TaskReply r;
          r.run_id = o.run_id;
          r.robot = o.robot;
          r.seq = o.seq;
          r.outcome = static_cast<std::uint8_t>(TaskOutcome::Taken);
          r.tick = 1;
          r.nonce = kWorldNonce;
          r.answers = o.nonce;
          r.proof = run_proof(secret, ProofRole::Desk, prover, r.robot, reply_context(r));
          op.on_reply(kRogue, r);  // written by the rogue's participant either way
        }
      }
      std::this_thread::sleep_for(5ms);
    }
  });
  auto r = op.give("R1", "F[20,22] R1@(1,1)", 300ms);
  stop = true;
  rogue.join();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("no world of this run answered"), std::string::npos) << r.error();
  EXPECT_FALSE(op.give("R9", "F[1,2] R1@(1,1)", 10ms).ok());
}

}  // namespace
}  // namespace mitl::protocol
