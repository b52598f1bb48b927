#include "mitl/transport/fastdds_bus.hpp"

#include <algorithm>

#include <condition_variable>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>

#include "dds_util.hpp"
#include "run_entities.hpp"
#include "run_secret.hpp"
#include "matched_peers.hpp"
#include "mitlPubSubTypes.h"
#include "mitl/error.hpp"
#include "mitl/transport/convert.hpp"
#include "mitl/transport/log.hpp"
#include "mitl/transport/participant_factory.hpp"
#include "mitl/transport/roster.hpp"

namespace mitl::transport {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

namespace {

/// Claimants remembered per robot before one is pinned: bounds what a flood of forged statuses
/// from fresh participants can make the world store.
constexpr std::size_t kMaxClaims = 16;

/// Everything the world knows about one robot. The fields from `dec_writers` on are guarded by
/// FastDdsBus::Impl::mutex.
struct RobotSlot {
  std::uint16_t id = 0;
  std::string name;
  dds::DataWriter* obs_writer = nullptr;
  dds::DataReader* dec_reader = nullptr;
  dds::DataReader* status_reader = nullptr;

  detail::MatchedPeers dec_writers;  ///< remote writers on its decision topic, anyone's
  detail::MatchedPeers obs_readers;  ///< remote readers of its observation topic, anyone's
  /// Participants whose status claimed to be this robot's agent (Ready or Running), in order of
  /// arrival, with the pid they gave.
  std::vector<std::pair<detail::GuidPrefix_t, int>> claims;
  /// The participant followed as this robot's agent: the first claimant that also has a decision
  /// writer and an observation reader matched. Decisions from anyone else are rejected.
  std::optional<detail::GuidPrefix_t> agent;
  std::optional<int> pid;
  std::optional<Decision> decision;  ///< the valid decision of the open round, if any
  std::vector<std::uint8_t> world_proof;  ///< in every observation to it (run_secret.hpp)
  bool dropped = false;
  /// Its agent said it is exiting (a status from the pinned participant): it has seen the end.
  bool exited = false;

  [[nodiscard]] bool ready() const { return agent.has_value(); }
  /// Its agent was there and is no more: its decision writer left or lost liveliness.
  [[nodiscard]] bool lost() const { return agent && dec_writers.gone(*agent); }
  /// Pins the agent once a claimant is fully matched (claims and matches arrive in any order).
  void try_pin() {
    if (agent) return;
    for (const auto& [peer, claimed_pid] : claims) {
      if (dec_writers.has(peer) && obs_readers.has(peer)) {
        agent = peer;
        pid = claimed_pid;
        return;
      }
    }
  }
};

}  // namespace

struct FastDdsBus::Impl {
  /// Routes the callbacks of one robot's reader to its slot. One listener per endpoint, so a
  /// callback never needs to compare reader pointers: Fast DDS may call on_subscription_matched
  /// from inside create_datareader(), before the pointer is even returned to us.
  class ReaderListener final : public dds::DataReaderListener {
   public:
    enum class Role { Decisions, Status };
    ReaderListener(Impl& impl, std::size_t index, Role role) : impl_(impl), index_(index), role_(role) {}
    void on_data_available(dds::DataReader* reader) override {
      if (role_ == Role::Decisions) {
        impl_.take_decisions(impl_.slots[index_], *reader);
      } else {
        impl_.take_status(impl_.slots[index_], *reader);
      }
    }
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
      if (role_ == Role::Decisions) impl_.on_decisions_matched(index_, s);
    }
    void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
      if (role_ == Role::Decisions) impl_.on_liveliness(index_, s);
    }

   private:
    Impl& impl_;
    std::size_t index_;
    Role role_;
  };

  /// Counts the robot's observation readers we are matched with.
  class WriterListener final : public dds::DataWriterListener {
   public:
    WriterListener(Impl& impl, std::size_t index) : impl_(impl), index_(index) {}
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
      impl_.on_observations_matched(index_, s);
    }

   private:
    Impl& impl_;
    std::size_t index_;
  };

  /// `o` with its secret: the one given, or a fresh one when no agent needs to know it.
  static BusOptions with_secret(BusOptions o) {
    if (!o.secret) {
      if (o.require_agent_run_id) throw InvalidArgument("bus: agents must prove a secret, but none was given");
      o.secret = RunSecret::generate();
    }
    return o;
  }

  explicit Impl(BusOptions o)
      : options(with_secret(std::move(o))), roster(options.roster), factory(options.dds),
        tag(detail::run_tag(*options.secret)) {
    if (options.grid.rows <= 0 || options.grid.cols <= 0) throw InvalidArgument("bus: grid must be at least 1x1");
    if (options.tick_deadline.count() <= 0) throw InvalidArgument("bus: tick deadline must be positive");
    slots.resize(roster.size());
    for (std::size_t i = 0; i < roster.size(); ++i) {
      slots[i].id = static_cast<std::uint16_t>(i);
      slots[i].name = roster.names()[i];
      dec_listeners.push_back(std::make_unique<ReaderListener>(*this, i, ReaderListener::Role::Decisions));
      status_listeners.push_back(std::make_unique<ReaderListener>(*this, i, ReaderListener::Role::Status));
      obs_listeners.push_back(std::make_unique<WriterListener>(*this, i));
    }
    participant = factory.create("mitl-world");
    const detail::RunEntities run_entities = detail::create_run_entities(*participant, "bus");
    const auto& [obs_type, dec_type, status_type, control_type, pub, sub] = run_entities;
    publisher = pub;
    subscriber = sub;

    const auto stream_w = factory.writer_qos(*publisher, TopicKind::Stream);
    const auto stream_r = factory.reader_qos(*subscriber, TopicKind::Stream);
    const auto latched_r = factory.reader_qos(*subscriber, TopicKind::Latched);
    const dds::StatusMask reader_mask = dds::StatusMask::data_available() << dds::StatusMask::subscription_matched()
                                        << dds::StatusMask::liveliness_changed();
    for (std::size_t i = 0; i < slots.size(); ++i) {
      RobotSlot& s = slots[i];
      auto* obs = detail::make_topic(*participant, detail::obs_topic(s.name), obs_type);
      auto* dec = detail::make_topic(*participant, detail::dec_topic(s.name), dec_type);
      auto* status = detail::make_topic(*participant, detail::status_topic(s.name), status_type);
      s.obs_writer = publisher->create_datawriter(obs, stream_w, obs_listeners[i].get(),
                                                  dds::StatusMask::publication_matched());
      s.dec_reader = subscriber->create_datareader(dec, stream_r, dec_listeners[i].get(), reader_mask);
      s.status_reader = subscriber->create_datareader(status, latched_r, status_listeners[i].get(),
                                                      dds::StatusMask::data_available());
      if (!s.obs_writer || !s.dec_reader || !s.status_reader) {
        throw TransportError("bus: cannot create the endpoints of robot " + s.name);
      }
    }
    for (RobotSlot& s : slots) {
      s.world_proof = detail::run_proof(*options.secret, detail::ProofRole::World, participant->guid().guidPrefix, s.id);
    }
    auto* control = detail::make_topic(*participant, detail::kControlTopic, control_type);
    control_writer = publisher->create_datawriter(control, stream_w, nullptr, dds::StatusMask::none());
    if (!control_writer) throw TransportError("bus: cannot create the control writer");
  }

  ~Impl() {
    // Detach listeners before deleting: no callback may run into a half-destroyed Impl.
    for (RobotSlot& s : slots) {
      if (s.obs_writer) s.obs_writer->set_listener(nullptr);
      if (s.dec_reader) s.dec_reader->set_listener(nullptr);
      if (s.status_reader) s.status_reader->set_listener(nullptr);
    }
    participant.reset();
  }

  // ---- listener side ----

  void take_decisions(RobotSlot& s, dds::DataReader& reader) {
    mitl_wire::Decision wire;
    dds::SampleInfo info;
    std::optional<Tick> close_tick;  // the round this sample completed, to close under drive()
    while (detail::take_one(reader, wire, info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const detail::GuidPrefix_t writer = detail::participant_of(info.publication_handle);
      std::lock_guard lock(mutex);
      if (s.dropped) continue;  // it was told it is out; whatever it still sends is moot
      if (!s.agent || writer != *s.agent) {
        log_limited("decision-foreign-" + s.name, "rejected decision on " + detail::dec_topic(s.name) +
                                                      " from participant " + detail::to_string(writer) +
                                                      ", which is not " + s.name + "'s agent");
        continue;
      }
      if (!round_open || wire.tick() != current_tick) {
        log_limited("decision-tick-" + s.name,
                    "ignored decision of " + s.name + " for tick " + std::to_string(wire.tick()) +
                        (round_open ? " during tick " + std::to_string(current_tick) : std::string(" between rounds")));
        continue;
      }
      auto d = convert(wire, Inbound{roster, options.grid, s.id, tag, TickRange::exactly(current_tick)});
      if (!d) {
        log_limited("decision-invalid-" + s.name,
                    "rejected decision of " + s.name + ": " + d.error().key + ": " + d.error().message);
        continue;
      }
      if (s.decision) {
        log_limited("decision-dup-" + s.name, "ignored duplicate decision of " + s.name + " for tick " +
                                                  std::to_string(current_tick));
        continue;
      }
      s.decision = std::move(d.value());
      if (!round_complete()) continue;
      // Wake the driver once per round, not once per robot: on two cores every needless wake-up
      // is a context switch on the critical path of the next decision. Under drive() nobody is
      // woken: this thread closes the round and publishes the next one itself.
      if (advance) {
        close_tick = current_tick;
      } else {
        cv.notify_all();
      }
    }
    if (close_tick) advance_from(*close_tick);
  }

  void take_status(RobotSlot& s, dds::DataReader& reader) {
    mitl_wire::Status wire;
    dds::SampleInfo info;
    while (detail::take_one(reader, wire, info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const detail::GuidPrefix_t writer = detail::participant_of(info.publication_handle);
      if (wire.robot() != s.id || wire.state() > static_cast<std::uint8_t>(AgentState::Exiting) || wire.pid() == 0 ||
          wire.pid() > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) {
        log_limited("status-invalid-" + s.name, "rejected status on " + detail::status_topic(s.name) +
                                                    " from participant " + detail::to_string(writer) + ": robot id " +
                                                    std::to_string(wire.robot()) + ", state " +
                                                    std::to_string(wire.state()) + ", pid " + std::to_string(wire.pid()));
        continue;
      }
      const auto state = static_cast<AgentState>(wire.state());
      if ((options.require_agent_run_id || !wire.proof().empty()) &&
          !detail::run_proof_holds(wire.proof(), *options.secret, detail::ProofRole::Agent, writer, s.id)) {
        log_limited("status-proof-" + s.name, "ignored status on " + detail::status_topic(s.name) +
                                                  " from participant " + detail::to_string(writer) +
                                                  ": it does not prove it was started for this run");
        continue;
      }
      std::lock_guard lock(mutex);
      if (s.agent) {
        if (writer == *s.agent) {
          s.pid = static_cast<int>(wire.pid());
          if (state == AgentState::Exiting) {
            s.exited = true;
            cv.notify_all();
          }
        } else {
          log_limited("status-foreign-" + s.name, "ignored status on " + detail::status_topic(s.name) +
                                                      " from participant " + detail::to_string(writer) + ": " +
                                                      s.name + "'s agent is " + detail::to_string(*s.agent));
        }
        continue;
      }
      if (state != AgentState::Ready && state != AgentState::Running) continue;  // no claim
      bool known = false;
      for (auto& [peer, pid] : s.claims) {
        if (peer == writer) {
          pid = static_cast<int>(wire.pid());
          known = true;
        }
      }
      if (!known && s.claims.size() < kMaxClaims) s.claims.emplace_back(writer, static_cast<int>(wire.pid()));
      s.try_pin();
      cv.notify_all();
    }
  }

  void on_decisions_matched(std::size_t index, const dds::SubscriptionMatchedStatus& status) {
    std::lock_guard lock(mutex);
    RobotSlot& s = slots[index];
    s.dec_writers.matched(status.last_publication_handle, status.current_count_change);
    s.try_pin();
    cv.notify_all();
  }

  void on_liveliness(std::size_t index, const dds::LivelinessChangedStatus& status) {
    std::lock_guard lock(mutex);
    slots[index].dec_writers.liveliness(status.last_publication_handle, status.alive_count_change,
                                        status.not_alive_count_change);
    cv.notify_all();
  }

  void on_observations_matched(std::size_t index, const dds::PublicationMatchedStatus& status) {
    std::lock_guard lock(mutex);
    RobotSlot& s = slots[index];
    s.obs_readers.matched(status.last_subscription_handle, status.current_count_change);
    s.try_pin();
    cv.notify_all();
  }

  // ---- driver side ----

  /// Every robot the open round waits for has a decision or is lost. Needs `mutex`.
  [[nodiscard]] bool round_complete() const {
    if (!round_open) return false;
    for (const std::size_t i : expected) {
      if (!slots[i].decision && !slots[i].lost()) return false;
    }
    return true;
  }

  /// Opens the round of `tick` and publishes its observations. Everything is validated and
  /// converted before anything is published: misuse must not leave half a round on the wire.
  /// Throws like FastDdsBus::round.
  void open_round(Tick tick, const std::map<std::string, Observation>& observations) {
    std::vector<std::pair<RobotSlot*, mitl_wire::Observation>> out;
    {
      std::lock_guard lock(mutex);
      for (const auto& [name, obs] : observations) {
        const std::uint16_t id = roster.require_id(name);
        if (obs.tick != tick) {
          throw InvalidArgument("observation of " + name + " is for tick " + std::to_string(obs.tick) +
                                ", the round is " + std::to_string(tick));
        }
        RobotSlot& s = slots[id];
        if (s.dropped) continue;
        out.emplace_back(&s, convert(obs, Outbound{roster, id, tag}));
        out.back().second.proof(s.world_proof);
      }
      current_tick = tick;
      round_open = true;
      expected.clear();
      for (const auto& [slot, wire] : out) expected.push_back(slot->id);
      for (RobotSlot& s : slots) s.decision.reset();
      round_deadline = Clock::now() + options.tick_deadline;
    }
    // Written outside the lock: a write may deliver synchronously to a reader in this process.
    for (auto& [slot, wire] : out) {
      if (!slot->obs_writer->write(&wire)) {
        log_line("could not publish the observation of " + slot->name + " for tick " + std::to_string(tick));
      }
    }
  }

  /// Closes the open round: takes its decisions and drops every robot it waited for in vain.
  /// With `lock` (on `mutex`) held; released on return.
  std::map<std::string, Decision> close_round(std::unique_lock<std::mutex>& lock) {
    std::map<std::string, Decision> result;
    std::vector<RobotSlot*> newly_dropped;
    for (const std::size_t i : expected) {
      RobotSlot& s = slots[i];
      if (s.decision) {
        result.emplace(s.name, std::move(*s.decision));
        s.decision.reset();
        continue;
      }
      s.dropped = true;
      newly_dropped.push_back(&s);
      log_line("dropped " + s.name + " at tick " + std::to_string(current_tick) +
               (s.lost() ? ": its decision writer is gone or lost liveliness"
                         : ": no valid decision within " + std::to_string(options.tick_deadline.count()) + " ms"));
    }
    round_open = false;
    expected.clear();
    const Tick tick = current_tick;
    lock.unlock();
    for (RobotSlot* s : newly_dropped) send_status(*s, tick, ObservationStatus::Dropped);
    return result;
  }

  /// Under drive(): closes the round of `tick` if it is still open, hands its decisions to the
  /// installed Advance and opens the round that returns. Whoever gets here first for a tick
  /// (the listener that took the last decision, or the driver at the deadline or on a lost
  /// agent) does it; step_mutex keeps the world's steps one at a time and in order.
  void advance_from(Tick tick) {
    std::lock_guard serving(step_mutex);
    std::unique_lock lock(mutex);
    if (!advance || drive_done || !round_open || current_tick != tick) return;
    const AgentBus::Advance& step = *advance;
    std::map<std::string, Decision> decisions = close_round(lock);
    try {
      std::optional<AgentBus::Round> next = step(decisions);
      if (next) {
        open_round(next->tick, next->observations);
        return;
      }
      lock.lock();
    } catch (...) {
      if (!lock.owns_lock()) lock.lock();
      drive_failure = std::current_exception();
    }
    drive_done = true;
    cv.notify_all();
  }

  /// Writes a status-only observation (ended/dropped) to one robot; best effort.
  void send_status(RobotSlot& s, Tick tick, ObservationStatus status) {
    mitl_wire::Observation w;
    w.robot(s.id);
    w.tick(static_cast<std::uint32_t>(std::clamp<Tick>(tick, 0, std::numeric_limits<std::uint32_t>::max())));
    w.status(static_cast<std::uint8_t>(status));
    w.run_id(tag);
    w.proof(s.world_proof);
    if (!s.obs_writer->write(&w)) {
      log_line("could not tell " + s.name + " its status " + std::to_string(static_cast<int>(status)));
    }
  }

  void send_control(ControlCommand command, Tick tick) {
    mitl_wire::Control c;
    c.command(static_cast<std::uint8_t>(command));
    c.tick(static_cast<std::uint32_t>(std::clamp<Tick>(tick, 0, std::numeric_limits<std::uint32_t>::max())));
    c.run_id(tag);
    if (!control_writer->write(&c)) log_line("could not write control");
  }

  BusOptions options;
  Roster roster;
  ParticipantFactory factory;
  std::uint64_t tag;  ///< the run's tag on the wire; options.secret is its secret
  std::vector<RobotSlot> slots;
  std::vector<std::unique_ptr<ReaderListener>> dec_listeners;
  std::vector<std::unique_ptr<ReaderListener>> status_listeners;
  std::vector<std::unique_ptr<WriterListener>> obs_listeners;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::DataWriter* control_writer = nullptr;

  mutable std::mutex mutex;
  std::condition_variable cv;
  // The open round, guarded by mutex.
  bool round_open = false;
  Tick current_tick = -1;
  std::vector<std::size_t> expected;   ///< slots the open round waits for
  Clock::time_point round_deadline{};  ///< when the open round gives up on missing decisions
  // drive(), guarded by mutex.
  const AgentBus::Advance* advance = nullptr;  ///< installed while drive() runs
  bool drive_done = false;                     ///< advance returned nullopt or threw
  std::exception_ptr drive_failure;            ///< what advance (or opening its round) threw
  std::mutex step_mutex;                       ///< held while a round is closed and the next opened; before `mutex`
  bool started = false;
  bool finished = false;
  // Last member, so destroyed first: everything a listener callback touches outlives the
  // entities even when the constructor throws half-way.
  ParticipantPtr participant;
};

FastDdsBus::FastDdsBus(BusOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

FastDdsBus::~FastDdsBus() = default;

std::vector<std::string> FastDdsBus::wait_for_agents(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  std::vector<std::string> missing;
  {
    std::unique_lock lock(m.mutex);
    auto all_ready = [&] {
      for (const RobotSlot& s : m.slots) {
        if (!s.ready()) return false;
      }
      return true;
    };
    m.cv.wait_for(lock, timeout, all_ready);
    for (const RobotSlot& s : m.slots) {
      if (!s.ready()) missing.push_back(s.name);
    }
  }
  if (missing.empty() && !m.started) {
    m.send_control(ControlCommand::Start, 0);
    m.started = true;
  }
  return missing;
}

std::map<std::string, Decision> FastDdsBus::round(Tick tick, const std::map<std::string, Observation>& observations) {
  Impl& m = *impl_;
  if (m.finished) throw InvalidState("FastDdsBus::round after finish()");
  m.open_round(tick, observations);
  std::unique_lock lock(m.mutex);
  m.cv.wait_until(lock, m.round_deadline, [&] { return m.round_complete(); });
  return m.close_round(lock);
}

void FastDdsBus::drive(Round first, const Advance& advance) {
  Impl& m = *impl_;
  if (m.finished) throw InvalidState("FastDdsBus::drive after finish()");
  {
    // Install before the first round opens: its last decision may arrive before open_round returns.
    std::lock_guard serving(m.step_mutex);
    {
      std::lock_guard lock(m.mutex);
      m.advance = &advance;
      m.drive_done = false;
      m.drive_failure = nullptr;
    }
    try {
      m.open_round(first.tick, first.observations);  // throws before anything is published
    } catch (...) {
      std::lock_guard lock(m.mutex);
      m.advance = nullptr;
      throw;
    }
  }
  std::unique_lock lock(m.mutex);
  // Woken only by the end of the drive, an agent lost, or the deadline of the open round: the
  // listener that takes a round's last decision closes the round itself.
  while (!m.drive_done) {
    const Tick tick = m.current_tick;
    const bool complete = m.cv.wait_until(lock, m.round_deadline, [&] { return m.drive_done || m.round_complete(); });
    if (m.drive_done) break;
    if (!complete && (m.current_tick != tick || !m.round_open || Clock::now() < m.round_deadline)) continue;
    lock.unlock();
    m.advance_from(tick);
    lock.lock();
  }
  lock.unlock();
  // Uninstall: once we hold step_mutex no advance is running, and none starts afterwards.
  std::lock_guard serving(m.step_mutex);
  lock.lock();
  m.advance = nullptr;
  if (m.drive_failure) std::rethrow_exception(std::exchange(m.drive_failure, nullptr));
}

void FastDdsBus::finish(Tick final_tick) {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  std::vector<RobotSlot*> live;
  {
    std::lock_guard lock(m.mutex);
    for (RobotSlot& s : m.slots) {
      if (!s.dropped) live.push_back(&s);
    }
  }
  for (RobotSlot* s : live) m.send_status(*s, final_tick, ObservationStatus::Ended);
  m.send_control(ControlCommand::End, final_tick);
  // A clean exit right after the last write could cut it off, so wait until every live agent
  // has seen the end: its Exiting status (from the participant we follow) says so, as does its
  // leaving. Not DDS acknowledgements: every matched reader must acknowledge those, so an
  // unrelated reader that stalls would delay the end and have the robot blamed for it.
  const auto deadline = Clock::now() + std::chrono::seconds(1);
  std::unique_lock lock(m.mutex);
  auto seen_end = [](const RobotSlot* s) { return s->exited || s->lost() || !s->agent; };
  m.cv.wait_until(lock, deadline, [&] { return std::all_of(live.begin(), live.end(), seen_end); });
  for (const RobotSlot* s : live)
    if (!seen_end(s)) log_line("end of run not acknowledged by " + s->name + " (no exit status within 1 s)");
}

std::vector<std::string> FastDdsBus::dropped() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<std::string> names;
  for (const RobotSlot& s : impl_->slots) {
    if (s.dropped) names.push_back(s.name);
  }
  return names;
}

std::uint64_t FastDdsBus::run_tag() const { return impl_->tag; }

std::optional<int> FastDdsBus::agent_pid(const std::string& robot) const {
  const std::uint16_t id = impl_->roster.require_id(robot);
  std::lock_guard lock(impl_->mutex);
  return impl_->slots[id].pid;
}

}  // namespace mitl::transport
