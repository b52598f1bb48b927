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
      impl_.obs_matched = s.current_count;
      if (s.current_count > 0) impl_.obs_ever_matched = true;
      impl_.cv.notify_all();
    }
    void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
      std::lock_guard lock(impl_.mutex);
      impl_.obs_alive = s.alive_count;
      if (s.alive_count > 0) impl_.obs_ever_alive = true;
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
        run(options.run_id), obs_listener(*this), control_listener(*this) {
    if (options.grid.rows <= 0 || options.grid.cols <= 0) throw InvalidArgument("link: grid must be at least 1x1");
    participant = factory.create("mitl-agent-" + options.robot);
    const std::string obs_type = detail::register_type<mitl_wire::ObservationPubSubType>(*participant);
    const std::string dec_type = detail::register_type<mitl_wire::DecisionPubSubType>(*participant);
    const std::string status_type = detail::register_type<mitl_wire::StatusPubSubType>(*participant);
    const std::string control_type = detail::register_type<mitl_wire::ControlPubSubType>(*participant);
    publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher || !subscriber) throw TransportError("link: cannot create publisher/subscriber");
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
    if (!status_writer->write(&s)) log_line("could not publish the status of " + options.robot);
  }

  /// The world was there and is no more (clean exit: unmatched; kill -9: liveliness lost).
  [[nodiscard]] bool world_lost() const {
    return (obs_ever_matched && obs_matched == 0) || (obs_ever_alive && obs_alive == 0);
  }

  void take_observations(dds::DataReader& reader) {
    mitl_wire::Observation wire;
    dds::SampleInfo info;
    while (reader.take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex);
      if (pending_end != LinkEnd::None) continue;
      if (!run && wire.robot() == id && wire.status() == static_cast<std::uint8_t>(ObservationStatus::Running)) {
        run = wire.run_id();
      }
      if (wire.robot() != id || !run || wire.run_id() != *run) {
        log_line("rejected observation on " + detail::obs_topic(options.robot) + ": robot id " +
                 std::to_string(wire.robot()) + ", run " + std::to_string(wire.run_id()));
        continue;
      }
      if (wire.status() == static_cast<std::uint8_t>(ObservationStatus::Ended)) {
        pending_end = LinkEnd::Ended;
      } else if (wire.status() == static_cast<std::uint8_t>(ObservationStatus::Dropped)) {
        pending_end = LinkEnd::Dropped;
      } else if (static_cast<Tick>(wire.tick()) <= last_queued) {
        log_line("ignored stale observation of " + options.robot + " for tick " + std::to_string(wire.tick()) +
                 " (have " + std::to_string(last_queued) + ")");
        continue;
      } else {
        // The status check inside convert() rejects any status value other than the three.
        auto o = convert(wire, Inbound{roster, options.grid, id, *run, TickRange{last_queued + 1, TickRange{}.max}});
        if (!o) {
          log_line("rejected observation of " + options.robot + ": " + o.error().key + ": " + o.error().message);
          continue;
        }
        last_queued = o->tick;
        queue.push_back(std::move(o.value()));
      }
      cv.notify_all();
    }
  }

  void take_control(dds::DataReader& reader) {
    mitl_wire::Control wire;
    dds::SampleInfo info;
    while (reader.take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex);
      if (!run && wire.command() == static_cast<std::uint8_t>(ControlCommand::Start)) run = wire.run_id();
      if (!run || wire.run_id() != *run) continue;  // another run's control: not for us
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
  std::optional<std::uint64_t> run;  // guarded by mutex once listeners run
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
  int obs_matched = 0;
  bool obs_ever_matched = false;
  int obs_alive = 0;
  bool obs_ever_alive = false;
  std::deque<Observation> queue;
  Tick last_queued = -1;
  LinkEnd pending_end = LinkEnd::None;
  // driver thread only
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
    const bool woke = m.cv.wait_until(lock, deadline, [&] {
      return !m.queue.empty() || m.pending_end != LinkEnd::None || m.world_lost() ||
             (m.obs_matched > 0 && !m.ready_sent);
    });
    if (!m.queue.empty()) {
      Observation o = std::move(m.queue.front());
      m.queue.pop_front();
      m.last_returned = o.tick;
      return o;
    }
    if (m.pending_end != LinkEnd::None) {
      m.end = m.pending_end;
    } else if (m.world_lost()) {
      m.end = LinkEnd::WorldLost;
      log_line(m.options.robot + ": the world went away");
    } else if (m.obs_matched > 0 && !m.ready_sent) {
      // Ready only once our reader matched the world's writer: from then on tick 0 reaches us.
      m.ready_sent = true;
      lock.unlock();
      m.write_status(AgentState::Ready, 0);
      lock.lock();
      continue;
    } else if (!woke) {
      m.end = LinkEnd::Timeout;
      log_line(m.options.robot + ": no observation within " +
               std::to_string((m.last_returned ? m.options.idle_timeout : m.options.startup_timeout).count()) + " ms");
    } else {
      continue;
    }
    return std::nullopt;
  }
}

void FastDdsWorldLink::reply(const Decision& decision) {
  Impl& m = *impl_;
  if (!m.last_returned) throw InvalidState("FastDdsWorldLink::reply before any observation");
  if (decision.tick != *m.last_returned) {
    throw InvalidArgument("decision for tick " + std::to_string(decision.tick) + ", the last observation was tick " +
                          std::to_string(*m.last_returned));
  }
  std::uint64_t run_id = 0;
  {
    std::lock_guard lock(m.mutex);
    run_id = *m.run;  // set: an observation was returned, which needs a run
  }
  mitl_wire::Decision wire = convert(decision, Outbound{m.roster, m.id, run_id});
  if (!m.dec_writer->write(&wire)) {
    log_line("could not publish the decision of " + m.options.robot + " for tick " + std::to_string(decision.tick));
  }
  if (!m.running_sent) {
    m.running_sent = true;
    m.write_status(AgentState::Running, decision.tick);
  }
}

LinkEnd FastDdsWorldLink::end_reason() const { return impl_->end; }

std::optional<std::uint64_t> FastDdsWorldLink::run_id() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->run;
}

}  // namespace mitl::transport
