#include "mitl/transport/fastdds_world_link.hpp"

#include <condition_variable>
#include <deque>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <unistd.h>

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

struct FastDdsWorldLink::Impl {
  /// The world's observations for us. A listener per reader, so no callback compares reader
  /// pointers: Fast DDS may report a match from inside create_datareader(), before it returns.
  class ObsListener final : public dds::DataReaderListener {
   public:
    explicit ObsListener(Impl& impl) : impl_(impl) {}
    void on_data_available(dds::DataReader* reader) override { impl_.take_observations(*reader); }
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
      std::lock_guard lock(impl_.mutex);
      impl_.obs_writers.matched(s.last_publication_handle, s.current_count_change);
      impl_.cv.notify_all();
    }
    void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
      std::lock_guard lock(impl_.mutex);
      impl_.obs_writers.liveliness(s.last_publication_handle, s.alive_count_change, s.not_alive_count_change);
      impl_.cv.notify_all();
    }

   private:
    Impl& impl_;
  };

  class ControlListener final : public dds::DataReaderListener {
   public:
    explicit ControlListener(Impl& impl) : impl_(impl) {}
    void on_data_available(dds::DataReader* reader) override { impl_.take_control(*reader); }

   private:
    Impl& impl_;
  };

  explicit Impl(LinkOptions o)
      : options(std::move(o)), roster(options.roster), factory(options.dds), id(roster.require_id(options.robot)),
        run(options.secret ? std::optional<std::uint64_t>(detail::run_tag(*options.secret)) : std::nullopt),
        obs_listener(*this), control_listener(*this) {
    if (options.grid.rows <= 0 || options.grid.cols <= 0) throw InvalidArgument("link: grid must be at least 1x1");
    participant = factory.create("mitl-agent-" + options.robot);
    const detail::RunEntities run_entities = detail::create_run_entities(*participant, "link");
    const auto& [obs_type, dec_type, status_type, control_type, pub, sub] = run_entities;
    publisher = pub;
    subscriber = sub;
    const dds::StatusMask mask = dds::StatusMask::data_available() << dds::StatusMask::subscription_matched()
                                 << dds::StatusMask::liveliness_changed();
    auto* obs = detail::make_topic(*participant, detail::obs_topic(options.robot), obs_type);
    auto* dec = detail::make_topic(*participant, detail::dec_topic(options.robot), dec_type);
    auto* status = detail::make_topic(*participant, detail::status_topic(options.robot), status_type);
    auto* control = detail::make_topic(*participant, detail::kControlTopic, control_type);
    obs_reader =
        subscriber->create_datareader(obs, factory.reader_qos(*subscriber, TopicKind::Stream), &obs_listener, mask);
    control_reader = subscriber->create_datareader(control, factory.reader_qos(*subscriber, TopicKind::Stream),
                                                   &control_listener, dds::StatusMask::data_available());
    dec_writer = publisher->create_datawriter(dec, factory.writer_qos(*publisher, TopicKind::Stream), nullptr,
                                              dds::StatusMask::none());
    status_writer = publisher->create_datawriter(status, factory.writer_qos(*publisher, TopicKind::Latched), nullptr,
                                                 dds::StatusMask::none());
    if (!obs_reader || !control_reader || !dec_writer || !status_writer) {
      throw TransportError("link: cannot create the endpoints of robot " + options.robot);
    }
    if (options.secret) {
      proof = detail::run_proof(*options.secret, detail::ProofRole::Agent, participant->guid().guidPrefix, id);
    }
    write_status(AgentState::Starting, 0);
  }

  ~Impl() {
    if (status_writer) write_status(AgentState::Exiting, last_returned.value_or(0));
    // Give the last decision and the exit status a chance to be acknowledged: deleting a
    // writer drops whatever it has not delivered yet.
    for (dds::DataWriter* w : {dec_writer, status_writer}) {
      if (w) (void)w->wait_for_acknowledgments(detail::to_dds(std::chrono::milliseconds(250)));
    }
    if (obs_reader) obs_reader->set_listener(nullptr);
    if (control_reader) control_reader->set_listener(nullptr);
    participant.reset();
  }

  void write_status(AgentState state, Tick tick) {
    mitl_wire::Status s;
    s.robot(id);
    s.pid(static_cast<std::uint32_t>(::getpid()));
    s.state(static_cast<std::uint8_t>(state));
    s.tick(static_cast<std::uint32_t>(std::clamp<Tick>(tick, 0, std::numeric_limits<std::uint32_t>::max())));
    s.proof(proof);  // vouches for us to the world; empty when we were not told the run
    if (!status_writer->write(&s)) log_line("could not publish the status of " + options.robot);
  }

  /// The world was there and is no more (clean exit: unmatched; kill -9: liveliness lost).
  /// Only the world we follow counts: before its first observation nobody does (a writer that
  /// came and went may have been anyone's), and the startup timeout bounds the wait.
  [[nodiscard]] bool world_lost() const { return world && obs_writers.gone(*world); }

  void take_observations(dds::DataReader& reader) {
    mitl_wire::Observation wire;
    dds::SampleInfo info;
    while (detail::take_one(reader, wire, info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const detail::GuidPrefix_t writer = detail::participant_of(info.publication_handle);
      std::optional<Observation> to_serve;
      {
        std::lock_guard lock(mutex);
        if (pending_end != LinkEnd::None) continue;
        if (world && writer != *world) {
          log_limited("obs-foreign", "rejected observation on " + detail::obs_topic(options.robot) +
                                         " from participant " + detail::to_string(writer) +
                                         ", which is not the world");
          continue;
        }
        // A run id is adopted only from an observation that passes validation: garbage that
        // merely names our robot must not decide which run we follow.
        const std::optional<std::uint64_t> expected_run = run ? run : std::optional<std::uint64_t>(wire.run_id());
        if (wire.robot() != id || wire.run_id() != *expected_run) {
          log_limited("obs-id", "rejected observation on " + detail::obs_topic(options.robot) + ": robot id " +
                                    std::to_string(wire.robot()) + ", run " + std::to_string(wire.run_id()));
          continue;
        }
        // Told the secret, we follow only a world that proves it knows it; one check suffices,
        // afterwards only that participant is heard. This is what keeps a rogue that read the
        // run tag off the wire from winning the race to our first observation (or from ending
        // our run with a forged "ended" before it starts).
        if (!world && options.secret &&
            !detail::run_proof_holds(wire.proof(), *options.secret, detail::ProofRole::World, writer, id)) {
          log_limited("obs-proof", "rejected observation on " + detail::obs_topic(options.robot) +
                                       " from participant " + detail::to_string(writer) +
                                       ": it does not prove it is this run's world");
          continue;
        }
        if (!run && wire.status() != static_cast<std::uint8_t>(ObservationStatus::Running)) {
          log_limited("obs-status", "rejected observation on " + detail::obs_topic(options.robot) + ": status " +
                                        std::to_string(wire.status()) + " before any running observation");
          continue;
        }
        if (wire.status() == static_cast<std::uint8_t>(ObservationStatus::Ended)) {
          pending_end = LinkEnd::Ended;
        } else if (wire.status() == static_cast<std::uint8_t>(ObservationStatus::Dropped)) {
          pending_end = LinkEnd::Dropped;
        } else if (static_cast<Tick>(wire.tick()) <= last_queued) {
          log_limited("obs-stale", "ignored stale observation of " + options.robot + " for tick " +
                                       std::to_string(wire.tick()) + " (have " + std::to_string(last_queued) + ")");
          continue;
        } else {
          // The status check inside convert() rejects any status value other than the three.
          // A run starts at tick 0 once every agent is ready, so the real world's first observation
          // is tick 0: a forged later tick cannot make us follow whoever sent it.
          const TickRange ticks = world ? TickRange{last_queued + 1, TickRange{}.max} : TickRange::exactly(0);
          auto o = convert(wire, Inbound{roster, options.grid, id, *expected_run, ticks});
          if (!o) {
            log_limited("obs-invalid",
                        "rejected observation of " + options.robot + ": " + o.error().key + ": " + o.error().message);
            continue;
          }
          run = expected_run;
          world = writer;  // from now on only this participant speaks for the world
          last_queued = o->tick;
          last_activity = Clock::now();
          if (step) {
            to_serve = std::move(o.value());
          } else {
            queue.push_back(std::move(o.value()));
          }
        }
        // serve() needs no wake-up per observation (it is not the one that answers).
        if (!to_serve) cv.notify_all();
      }
      if (to_serve) serve_one(*to_serve);
    }
  }

  /// Whether a waiting driver has something to do besides taking observations. Needs `mutex`.
  [[nodiscard]] bool must_wake() const {
    return pending_end != LinkEnd::None || world_lost() || (obs_writers.count() > 0 && !ready_sent);
  }

  /// Handles what must_wake() reported, with `lock` (on `mutex`) held: the end of the run for us
  /// (sets `end`, returns true) or the Ready handshake (returns false). Ready goes out once our
  /// reader matched a writer: from then on tick 0 reaches us.
  bool settle(std::unique_lock<std::mutex>& lock) {
    if (pending_end != LinkEnd::None) {
      end = pending_end;
      return true;
    }
    if (world_lost()) {
      end = LinkEnd::WorldLost;
      log_line(options.robot + ": the world went away");
      return true;
    }
    if (obs_writers.count() > 0 && !ready_sent) {
      ready_sent = true;
      lock.unlock();
      write_status(AgentState::Ready, 0);
      lock.lock();
    }
    return false;
  }

  void time_out(std::chrono::milliseconds waited) {
    end = LinkEnd::Timeout;
    log_line(options.robot + ": no observation within " + std::to_string(waited.count()) + " ms");
  }

  /// Runs the installed step on `o` and publishes its decision. Serialized by step_mutex, so a
  /// step never runs twice at once nor after serve() uninstalled it.
  void serve_one(const Observation& o) {
    std::lock_guard serving(step_mutex);
    const WorldLink::Step* s = nullptr;
    {
      std::lock_guard lock(mutex);
      if (pending_end != LinkEnd::None) return;
      s = step;
    }
    if (!s) return;
    try {
      publish((*s)(o));
    } catch (...) {
      std::lock_guard lock(mutex);
      failure = std::current_exception();
      pending_end = LinkEnd::Failed;
      cv.notify_all();
      return;
    }
    std::lock_guard lock(mutex);
    ++served;
  }

  /// Publishes `decision` (the answer to the observation of its tick) and, after the first one,
  /// status Running. Throws mitl::InvalidArgument when it does not fit the wire.
  void publish(const Decision& decision) {
    std::uint64_t run_id = 0;
    {
      std::lock_guard lock(mutex);
      run_id = *run;  // set: an observation was accepted, which needs a run
    }
    mitl_wire::Decision wire = convert(decision, Outbound{roster, id, run_id});
    if (!dec_writer->write(&wire)) {
      log_line("could not publish the decision of " + options.robot + " for tick " + std::to_string(decision.tick));
    }
    last_returned = decision.tick;
    if (!running_sent) {
      running_sent = true;
      write_status(AgentState::Running, decision.tick);
    }
  }

  void take_control(dds::DataReader& reader) {
    mitl_wire::Control wire;
    dds::SampleInfo info;
    while (detail::take_one(reader, wire, info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const detail::GuidPrefix_t writer = detail::participant_of(info.publication_handle);
      std::lock_guard lock(mutex);
      // Only a validated observation makes a world and a run known; Control has nothing to
      // validate, so it is heeded only from that world, for that run.
      if (!world || writer != *world || !run || wire.run_id() != *run) continue;
      if (wire.command() == static_cast<std::uint8_t>(ControlCommand::End) && pending_end == LinkEnd::None) {
        pending_end = LinkEnd::Ended;
        cv.notify_all();
      }
    }
  }

  LinkOptions options;
  Roster roster;
  ParticipantFactory factory;
  std::uint16_t id;
  std::optional<std::uint64_t> run;  ///< the run's tag; guarded by mutex once listeners run
  std::vector<std::uint8_t> proof;   ///< see run_secret.hpp; set before the first status
  ObsListener obs_listener;
  ControlListener control_listener;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::DataReader* obs_reader = nullptr;
  dds::DataReader* control_reader = nullptr;
  dds::DataWriter* dec_writer = nullptr;
  dds::DataWriter* status_writer = nullptr;

  mutable std::mutex mutex;
  std::condition_variable cv;
  // guarded by mutex
  detail::MatchedPeers obs_writers;          ///< remote writers of our observation topic, anyone's
  std::optional<detail::GuidPrefix_t> world;  ///< the world's participant, once it sent a valid observation
  std::deque<Observation> queue;
  Tick last_queued = -1;
  LinkEnd pending_end = LinkEnd::None;
  Clock::time_point last_activity{};       ///< when the last valid observation arrived
  const WorldLink::Step* step = nullptr;   ///< installed by serve()
  std::int64_t served = 0;
  std::exception_ptr failure;              ///< what the step threw
  std::mutex step_mutex;                   ///< held while a step runs; taken before `mutex`
  // driver thread only (with serve(): the thread running the step, under step_mutex)
  LinkEnd end = LinkEnd::None;
  std::optional<Tick> last_returned;
  bool ready_sent = false;
  bool running_sent = false;
  // Last member, so destroyed first: everything a listener callback touches outlives the
  // entities even when the constructor throws half-way.
  ParticipantPtr participant;
};

FastDdsWorldLink::FastDdsWorldLink(LinkOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

FastDdsWorldLink::~FastDdsWorldLink() = default;

std::optional<Observation> FastDdsWorldLink::next() {
  Impl& m = *impl_;
  if (m.end != LinkEnd::None) return std::nullopt;
  const auto deadline = Clock::now() + (m.last_returned ? m.options.idle_timeout : m.options.startup_timeout);
  std::unique_lock lock(m.mutex);
  for (;;) {
    const bool woke = m.cv.wait_until(lock, deadline, [&] { return !m.queue.empty() || m.must_wake(); });
    if (!m.queue.empty()) {
      Observation o = std::move(m.queue.front());
      m.queue.pop_front();
      m.last_returned = o.tick;
      return o;
    }
    if (m.settle(lock)) return std::nullopt;
    if (!woke) {
      m.time_out(m.last_returned ? m.options.idle_timeout : m.options.startup_timeout);
      return std::nullopt;
    }
  }
}

void FastDdsWorldLink::reply(const Decision& decision) {
  Impl& m = *impl_;
  if (!m.last_returned) throw InvalidState("FastDdsWorldLink::reply before any observation");
  if (decision.tick != *m.last_returned) {
    throw InvalidArgument("decision for tick " + std::to_string(decision.tick) + ", the last observation was tick " +
                          std::to_string(*m.last_returned));
  }
  m.publish(decision);
}

std::int64_t FastDdsWorldLink::serve(const Step& step) {
  Impl& m = *impl_;
  if (m.end != LinkEnd::None) return 0;
  {
    // Install the step and serve what is queued, in order, before the listener may serve newer
    // ticks: it waits on step_mutex.
    std::lock_guard serving(m.step_mutex);
    std::deque<Observation> backlog;
    {
      std::lock_guard lock(m.mutex);
      m.step = &step;
      backlog.swap(m.queue);
    }
    for (const Observation& o : backlog) {
      m.publish(step(o));  // an exception here leaves with the step installed: uninstalled below
      std::lock_guard lock(m.mutex);
      ++m.served;
    }
  }
  const auto begin = Clock::now();
  std::unique_lock lock(m.mutex);
  // No wake-up per observation: the deadline is recomputed from the last one when it passes.
  auto deadline = [&] {
    return m.last_queued >= 0 ? m.last_activity + m.options.idle_timeout : begin + m.options.startup_timeout;
  };
  for (;;) {
    const bool woke = m.cv.wait_until(lock, deadline(), [&] { return m.must_wake(); });
    if (m.settle(lock)) break;
    if (!woke && Clock::now() >= deadline()) {
      m.time_out(m.last_queued >= 0 ? m.options.idle_timeout : m.options.startup_timeout);
      break;
    }
  }
  lock.unlock();
  // Uninstall: once we hold step_mutex no step is running, and none starts afterwards.
  std::lock_guard serving(m.step_mutex);
  lock.lock();
  m.step = nullptr;
  const std::int64_t served = m.served;
  if (m.failure) {
    m.end = LinkEnd::Failed;
    std::rethrow_exception(m.failure);
  }
  return served;
}

LinkEnd FastDdsWorldLink::end_reason() const { return impl_->end; }

std::optional<std::uint64_t> FastDdsWorldLink::run_tag() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->run;
}

}  // namespace mitl::transport
