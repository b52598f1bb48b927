#include "rogue.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <iostream>
#include <mutex>
#include <thread>
#include <unistd.h>

#include "bad_samples.hpp"
#include "dds_util.hpp"
#include "malformed.hpp"
#include "mitl/base/error.hpp"
#include "participant_factory.hpp"
#include "mitl/protocol/roster.hpp"
#include "mitlPubSubTypes.h"
#include "raw_type.hpp"
#include "selection.hpp"

namespace mitl::rogue {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::types::ReturnCode_t;
using transport::TopicKind;
using Clock = std::chrono::steady_clock;

namespace {

/// Registers RawType<PubSub> (the real type's name) with `participant`; returns the name.
template <class PubSub>
std::string register_raw(dds::DomainParticipant& participant) {
  dds::TypeSupport type(new RawType<PubSub>());
  // As dds_util.hpp: no type information on the wire, exactly like the real endpoints.
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  const std::string name = type.get_type_name();
  if (type.register_type(&participant) != ReturnCode_t::RETCODE_OK) {
    throw transport::TransportError("rogue: cannot register raw type " + name);
  }
  return name;
}

/// What a sniffer listens to.
enum class Sniffed { Observations, Statuses, Control };

/// One robot's endpoints: typed writers and a decoy reader (participant A), raw writers and
/// the sniffers (B).
struct RobotEndpoints {
  dds::DataWriter* dec = nullptr;
  dds::DataWriter* status = nullptr;
  dds::DataWriter* obs = nullptr;
  dds::DataReader* obs_decoy = nullptr;
  dds::DataWriter* dec_huge = nullptr;  ///< depth RogueOptions::huge_depth (10 MB samples)
  dds::DataWriter* obs_huge = nullptr;
  dds::DataWriter* dec_raw = nullptr;
  dds::DataWriter* status_raw = nullptr;
  dds::DataWriter* obs_raw = nullptr;
  dds::DataReader* obs_sniff = nullptr;
  dds::DataReader* status_sniff = nullptr;
  std::size_t next_dec = 0, next_status = 0, next_obs = 0, next_react = 0;  ///< rotation positions
  std::array<std::size_t, 4> next_raw{};                                    ///< per WireKind
};

}  // namespace

struct Rogue::Impl {
  /// Feeds what the run's processes write on obs/<R>, status/<R> or control to sniff().
  class Sniffer final : public dds::DataReaderListener {
   public:
    Sniffer(Impl& impl, Sniffed what, std::size_t robot) : impl_(impl), what_(what), robot_(robot) {}
    void on_data_available(dds::DataReader* reader) override { impl_.sniff(*reader, what_, robot_); }

   private:
    Impl& impl_;
    Sniffed what_;
    std::size_t robot_;  ///< unused for Control
  };

  explicit Impl(RogueOptions o)
      : options(std::move(o)), roster(options.roster), factory(options.dds), selection(options.only),
        rng(options.seed), react_rng(options.seed ^ 0x9e3779b97f4a7c15ULL),
        pid(static_cast<std::uint32_t>(::getpid())) {
    if (options.grid.rows <= 0 || options.grid.cols <= 0) throw InvalidArgument("rogue: grid must be at least 1x1");
    if (options.period.count() <= 0) throw InvalidArgument("rogue: period must be positive");
    robots.resize(roster.size());
    proofs.resize(roster.size());
    for (std::size_t i = 0; i < roster.size(); ++i) {
      // Rotations offset by robot, so that at any moment the robots see different variants.
      robots[i].next_dec = robots[i].next_status = robots[i].next_obs = robots[i].next_react = i;
      obs_sniffers.push_back(std::make_unique<Sniffer>(*this, Sniffed::Observations, i));
      status_sniffers.push_back(std::make_unique<Sniffer>(*this, Sniffed::Statuses, i));
    }
    control_sniffer = std::make_unique<Sniffer>(*this, Sniffed::Control, 0);
    // Two participants in one process deadlock in Fast DDS 2.9.1 when their builtin liveliness
    // (WLP) is delivered intraprocess: each event thread holds its own PDP mutex while taking
    // the other's (seen with gdb: WLP::send_liveliness_message -> WLPListener vs
    // PDP::assert_remote_participant_liveliness). Over the transports they behave like two
    // processes. Set after the factory loaded any profile, which could carry library settings.
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
    typed = factory.create("mitl-rogue");
    raw = factory.create("mitl-rogue-raw");
    typed_prefix = typed->guid().guidPrefix;
    raw_prefix = raw->guid().guidPrefix;
    create_typed();
    create_raw();
  }

  ~Impl() {
    stopping = true;
    // Detach the sniffers first: no callback may run into a half-destroyed Impl.
    for (RobotEndpoints& r : robots) {
      if (r.obs_sniff) r.obs_sniff->set_listener(nullptr);
      if (r.status_sniff) r.status_sniff->set_listener(nullptr);
    }
    if (control_sniff) control_sniff->set_listener(nullptr);
    raw.reset();
    typed.reset();
  }

  /// Participant A: the real (guarded) types; writers of bad but well-formed samples.
  void create_typed() {
    namespace d = transport::detail;
    const std::string dec_t = d::register_type<mitl_wire::DecisionPubSubType>(*typed);
    const std::string obs_t = d::register_type<mitl_wire::ObservationPubSubType>(*typed);
    const std::string status_t = d::register_type<mitl_wire::StatusPubSubType>(*typed);
    const std::string control_t = d::register_type<mitl_wire::ControlPubSubType>(*typed);
    auto* pub = typed->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    auto* sub = typed->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!pub || !sub) throw transport::TransportError("rogue: cannot create the typed publisher/subscriber");
    const auto stream = factory.writer_qos(*pub, TopicKind::Stream);
    const auto latched = factory.writer_qos(*pub, TopicKind::Latched);
    auto huge = stream;  // writers of 10 MB samples: their depth is an option (memory)
    huge.history().depth = options.huge_depth;
    huge.resource_limits().max_samples_per_instance = options.huge_depth;
    // The decoy holds one sample and is never read: it exists to be matched, so that this
    // participant looks like an agent (a writer on dec/<R> and a reader on obs/<R>).
    auto decoy = factory.reader_qos(*sub, TopicKind::Stream);
    decoy.history().depth = 1;
    decoy.resource_limits().max_samples_per_instance = 1;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const std::string& name = roster.names()[i];
      RobotEndpoints& r = robots[i];
      auto* dec_topic = d::make_topic(*typed, d::dec_topic(name), dec_t);
      r.dec = pub->create_datawriter(dec_topic, stream);
      r.dec_huge = pub->create_datawriter(dec_topic, huge);
      r.status = pub->create_datawriter(d::make_topic(*typed, d::status_topic(name), status_t), latched);
      auto* obs_topic = d::make_topic(*typed, d::obs_topic(name), obs_t);
      r.obs = pub->create_datawriter(obs_topic, stream);
      r.obs_huge = pub->create_datawriter(obs_topic, huge);
      r.obs_decoy = sub->create_datareader(obs_topic, decoy);
      if (!r.dec || !r.dec_huge || !r.status || !r.obs || !r.obs_huge || !r.obs_decoy) {
        throw transport::TransportError("rogue: cannot create the typed endpoints for " + name);
      }
    }
    control = pub->create_datawriter(d::make_topic(*typed, d::kControlTopic, control_t), stream);
    if (!control) throw transport::TransportError("rogue: cannot create the control writer");
  }

  /// Participant B: RawType under the real names; writers of malformed payloads, and sniffers.
  void create_raw() {
    namespace d = transport::detail;
    const std::string dec_t = register_raw<mitl_wire::DecisionPubSubType>(*raw);
    const std::string obs_t = register_raw<mitl_wire::ObservationPubSubType>(*raw);
    const std::string status_t = register_raw<mitl_wire::StatusPubSubType>(*raw);
    const std::string control_t = register_raw<mitl_wire::ControlPubSubType>(*raw);
    auto* pub = raw->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    auto* sub = raw->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!pub || !sub) throw transport::TransportError("rogue: cannot create the raw publisher/subscriber");
    const auto stream = factory.writer_qos(*pub, TopicKind::Stream);
    const auto latched = factory.writer_qos(*pub, TopicKind::Latched);
    // Sniffers keep one sample: they are read at once, and a deeper history would hoard the
    // rogue's own 10 MB observations (a pooled payload keeps the largest size it ever held).
    auto reader = factory.reader_qos(*sub, TopicKind::Stream);
    reader.history().depth = 1;
    reader.resource_limits().max_samples_per_instance = 1;
    const auto latched_reader = factory.reader_qos(*sub, TopicKind::Latched);
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const std::string& name = roster.names()[i];
      RobotEndpoints& r = robots[i];
      auto* obs_topic = d::make_topic(*raw, d::obs_topic(name), obs_t);
      auto* status_topic = d::make_topic(*raw, d::status_topic(name), status_t);
      r.dec_raw = pub->create_datawriter(d::make_topic(*raw, d::dec_topic(name), dec_t), stream);
      r.status_raw = pub->create_datawriter(status_topic, latched);
      r.obs_raw = pub->create_datawriter(obs_topic, stream);
      // Sniffing with the raw type: the generated one may throw on our own malformed payloads.
      const auto mask = dds::StatusMask::data_available();
      r.obs_sniff = sub->create_datareader(obs_topic, reader, obs_sniffers[i].get(), mask);
      r.status_sniff = sub->create_datareader(status_topic, latched_reader, status_sniffers[i].get(), mask);
      if (!r.dec_raw || !r.status_raw || !r.obs_raw || !r.obs_sniff || !r.status_sniff) {
        throw transport::TransportError("rogue: cannot create raw endpoints for " + name);
      }
    }
    auto* control_topic = d::make_topic(*raw, d::kControlTopic, control_t);
    control_raw = pub->create_datawriter(control_topic, stream);
    control_sniff =
        sub->create_datareader(control_topic, reader, control_sniffer.get(), dds::StatusMask::data_available());
    if (!control_raw || !control_sniff) throw transport::TransportError("rogue: cannot create raw control endpoints");
  }

  // ---- sniffing (listener threads) ----

  /// Learns the run id from whatever the run's own processes write (an agent's Status carries
  /// the run id it was started with; the world's observations and control carry it too) and the
  /// tick from the world; answers each real observation with react().
  void sniff(dds::DataReader& reader, Sniffed what, std::size_t robot) {
    RawSample sample;
    dds::SampleInfo info;
    while (!stopping && reader.take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const GuidPrefix_t& from = info.sample_identity.writer_guid().guidPrefix;
      if (from == typed_prefix || from == raw_prefix) continue;  // our own garbage
      if (what == Sniffed::Observations) {
        mitl_wire::Observation o;
        if (!deserialize_real<mitl_wire::ObservationPubSubType>(sample.bytes, o) || o.robot() != robot) continue;
        learn(o.run_id(), o.tick());
        // Said at once (stderr is unbuffered): a test can tell whether the garbage met a run.
        if (!world_seen.exchange(true)) std::cerr << "mitl-rogue: heard the world\n";
        if (!forged.exchange(true)) forge_world();  // Control{Start} was missed: too late to win, sent anyway
        if (o.status() == static_cast<std::uint8_t>(protocol::ObservationStatus::Ended)) run_over = true;
        if (o.status() == static_cast<std::uint8_t>(protocol::ObservationStatus::Running)) react(robot, o.tick());
      } else if (what == Sniffed::Statuses) {
        mitl_wire::Status s;
        const bool decoded = deserialize_real<mitl_wire::StatusPubSubType>(sample.bytes, s);
        if (decoded && s.robot() == robot && !s.proof().empty()) {
          bool first = false;
          {
            std::lock_guard lock(proof_mutex);
            first = proofs[robot].empty();
            proofs[robot] = s.proof();
          }
          if (first) claim_all();  // replay it at once, racing the agent's own claim
        }
      } else {
        mitl_wire::Control c;
        if (deserialize_real<mitl_wire::ControlPubSubType>(sample.bytes, c)) {
          learn(c.run_id(), c.tick());
          if (c.command() == static_cast<std::uint8_t>(protocol::ControlCommand::Start) && !forged.exchange(true)) {
            forge_world();
          }
          if (c.command() == static_cast<std::uint8_t>(protocol::ControlCommand::End)) run_over = true;
        }
      }
    }
  }

  /// Remembers `run_id` as the real one and `tick` if it is the latest seen.
  void learn(std::uint64_t run_id, std::uint32_t tick) {
    real_run.store(run_id);
    run_known.store(true);
    std::uint32_t seen = last_tick.load();
    while (tick > seen && !last_tick.compare_exchange_weak(seen, tick)) {
    }
  }

  /// Garbage aimed at the round the world has just opened for `robot` at `tick`: a bad
  /// decision for that tick, and (raw-truncated) a decision for it and an observation for the
  /// next tick that both stop short of their run id, written while the real samples of the
  /// round are still being read.
  void react(std::size_t robot, std::uint32_t tick) {
    std::lock_guard lock(react_mutex);
    RobotEndpoints& r = robots[robot];
    Context c = context(robot, react_rng);
    c.tick = tick;
    if (!selection.decisions.empty()) {
      auto bad = bad_decision(selection.decisions[r.next_react++ % selection.decisions.size()], c);
      record(WireKind::Decision, bad.category, r.dec->write(&bad.sample), bad.real_run, true);
    }
    if (selected(options.only, Category::RawTruncated)) {
      for (auto [kind, writer] :
           {std::pair{WireKind::Decision, r.dec_raw}, std::pair{WireKind::Observation, r.obs_raw}}) {
        auto raw = truncated_before_run(kind, c);
        if (raw) record(kind, Category::RawTruncated, writer->write(&*raw), false, true);
      }
    }
  }

  /// The moment the run id leaks (an agent's first Status), a claim with an impossible pid on
  /// every robot's status topic: it then races the real agents' Ready to the world.
  void claim_all() {
    to_every_robot(WireKind::Status, Category::BadStatus, &RobotEndpoints::status, bad_claim);
  }

  /// The moment the run starts (Control{Start}, which shows the run tag; or the first of the
  /// world's observations, should Start have been missed), a valid-looking tick-0 observation
  /// to every robot, racing the world's own first one.
  void forge_world() {
    to_every_robot(WireKind::Observation, Category::ForgedWorld, &RobotEndpoints::obs, forged_world);
  }

  /// make(context of robot i) on every robot i's `writer` at once (reactive), if `category` is
  /// selected.
  template <class Make>
  void to_every_robot(WireKind kind, Category category, dds::DataWriter* RobotEndpoints::*writer, Make make) {
    if (!selected(options.only, category)) return;
    std::lock_guard lock(react_mutex);
    for (std::size_t i = 0; i < robots.size(); ++i) {
      auto bad = make(context(i, react_rng));
      record(kind, bad.category, (robots[i].*writer)->write(&bad.sample), bad.real_run, true);
    }
  }

  // ---- writing ----

  /// What the variants for `robot`'s topics need right now, drawing randomness from `gen`.
  Context context(std::size_t robot, std::mt19937_64& gen) const {
    Context c;
    c.robot = static_cast<std::uint16_t>(robot);
    c.other = static_cast<std::uint16_t>((robot + 1) % roster.size());
    c.grid = options.grid;
    if (run_known.load()) c.run = real_run.load();
    c.tick = last_tick.load();
    c.pid = pid;
    c.rng = &gen;
    {
      std::lock_guard lock(proof_mutex);
      if (robot < proofs.size()) c.proof = proofs[robot];
    }
    return c;
  }

  /// Counts one write (refused ones apart) for the summary line.
  void record(WireKind kind, Category category, bool written, bool real, bool reactive) {
    std::lock_guard lock(report_mutex);
    if (!written) {
      ++report.refused;
      return;
    }
    ++report.by_category[static_cast<std::size_t>(category)];
    switch (kind) {
      case WireKind::Decision: ++report.decisions; break;
      case WireKind::Observation: ++report.observations; break;
      case WireKind::Status: ++report.statuses; break;
      case WireKind::Control: ++report.controls; break;
    }
    if (real) ++report.with_real_run;
    if (reactive) ++report.reactive;
  }

  /// Writes the next of `variants` in rotation (advancing `next`), built by `make`.
  template <class Make>
  void typed_write(dds::DataWriter* w, WireKind kind, const std::vector<std::size_t>& variants, std::size_t& next,
                   const Context& c, Make make) {
    if (variants.empty()) return;
    auto bad = make(variants[next++ % variants.size()], c);
    record(kind, bad.category, w->write(&bad.sample), bad.real_run, false);
  }

  /// Writes the next selected raw category for `kind` in rotation (advancing `next`). Throws
  /// mitl::InvalidState when a payload cannot be built: the IDL changed under the markers.
  void raw_write(dds::DataWriter* w, WireKind kind, std::size_t robot, std::size_t& next) {
    const auto& cats = selection.raw[index(kind)];
    if (cats.empty()) return;
    const Category cat = cats[next++ % cats.size()];
    auto sample = make_raw(kind, cat, context(robot, rng));
    if (!sample) throw InvalidState("rogue: the " + std::string(name(cat)) + " payload cannot be built");
    record(kind, cat, w->write(&*sample), false, false);
  }

  /// One write of each kind on every topic.
  void cycle() {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      RobotEndpoints& r = robots[i];
      const Context c = context(i, rng);
      typed_write(r.dec, WireKind::Decision, selection.decisions, r.next_dec, c, bad_decision);
      typed_write(r.status, WireKind::Status, selection.statuses, r.next_status, c, bad_status);
      if (selected(options.only, Category::BadStatus)) {
        auto claim = bad_claim(c);
        record(WireKind::Status, claim.category, r.status->write(&claim.sample), claim.real_run, false);
      }
      typed_write(r.obs, WireKind::Observation, selection.observations, r.next_obs, c, bad_observation);
      raw_write(r.dec_raw, WireKind::Decision, i, r.next_raw[index(WireKind::Decision)]);
      raw_write(r.status_raw, WireKind::Status, i, r.next_raw[index(WireKind::Status)]);
      raw_write(r.obs_raw, WireKind::Observation, i, r.next_raw[index(WireKind::Observation)]);
    }
    const Context c = context(0, rng);
    typed_write(control, WireKind::Control, selection.controls, next_control, c, bad_control);
    raw_write(control_raw, WireKind::Control, 0, next_control_raw);
  }

  /// One 10 MB formula on the next robot's decision and/or observation topic.
  void huge() {
    const std::size_t i = next_huge++ % robots.size();
    const Context c = context(i, rng);
    if (options.huge_decisions) {
      auto d = huge_formula_decision(c, options.huge_formula_bytes);
      record(WireKind::Decision, d.category, robots[i].dec_huge->write(&d.sample), d.real_run, false);
    }
    if (options.huge_observations) {
      auto o = huge_formula_observation(c, options.huge_formula_bytes);
      record(WireKind::Observation, o.category, robots[i].obs_huge->write(&o.sample), o.real_run, false);
    }
  }

  RogueOptions options;
  protocol::Roster roster;
  transport::ParticipantFactory factory;
  Selection selection;
  std::mt19937_64 rng;        // main thread
  std::mt19937_64 react_rng;  // guarded by react_mutex
  std::uint32_t pid;
  std::vector<RobotEndpoints> robots;
  std::vector<std::unique_ptr<Sniffer>> obs_sniffers;
  std::vector<std::unique_ptr<Sniffer>> status_sniffers;
  std::unique_ptr<Sniffer> control_sniffer;
  dds::DataWriter* control = nullptr;
  dds::DataWriter* control_raw = nullptr;
  dds::DataReader* control_sniff = nullptr;
  std::size_t next_control = 0, next_control_raw = 0, next_huge = 0;
  GuidPrefix_t typed_prefix, raw_prefix;

  std::atomic<bool> stopping{false};
  std::atomic<bool> run_known{false};
  std::atomic<bool> world_seen{false};  ///< an observation of the world's has been read
  std::atomic<bool> forged{false};      ///< forge_world() ran (once, as soon as the run tag showed)
  std::atomic<bool> run_over{false};    ///< the world said the run ended (End / Ended)
  std::atomic<std::uint64_t> real_run{0};
  std::atomic<std::uint32_t> last_tick{0};
  std::mutex react_mutex;
  mutable std::mutex proof_mutex;
  std::vector<std::vector<std::uint8_t>> proofs;  ///< per robot, sniffed from its agent; guarded by proof_mutex
  std::mutex report_mutex;
  RogueReport report;  // guarded by report_mutex
  // Last members, so destroyed first: everything a callback touches outlives the entities.
  transport::ParticipantPtr typed;
  transport::ParticipantPtr raw;
};

Rogue::Rogue(RogueOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Rogue::~Rogue() = default;

RogueReport Rogue::run(const std::atomic<bool>& stop) {
  Impl& m = *impl_;
  const auto start = Clock::now();
  const auto end = start + m.options.duration;
  auto next_huge = start + m.options.huge_every;
  bool huge_in_run = false;  // a 10 MB sample was written after the world was first seen
  for (auto next = start; !stop.load() && Clock::now() < end;) {
    m.cycle();
    // With claims selected, 10 MB samples only once the run is on: before it they would starve
    // the claims' race with the real agents' Ready (bad_claim) on two cores.
    // None once the world said the run is over either: its processes then leave, and Fast DDS
    // 2.9.1 can deadlock a writer that is still sending a fragmented sample to a participant
    // being removed (gdb: PDP::remove_remote_participant -> StatefulWriter::matched_reader_remove
    // against the flow controller's RTPSMessageGroup::send).
    const bool claims = selected(m.options.only, Category::BadStatus);
    const bool on = (m.world_seen.load() || !claims) && !m.run_over.load();
    // The first 10 MB sample once the world has spoken goes out at once, whatever the pace:
    // an idle machine runs a whole case study in less than huge_every.
    const bool world_now = m.world_seen.load();
    if (m.selection.huge && on && (Clock::now() >= next_huge || (world_now && !huge_in_run))) {
      m.huge();
      huge_in_run = huge_in_run || world_now;
      next_huge = Clock::now() + m.options.huge_every;  // no burst to catch up on a late start
    }
    // A cycle slower than the period (a loaded machine) is followed by the next one at once,
    // without a backlog of cycles to make up for.
    next = std::max(next + m.options.period, Clock::now());
    std::this_thread::sleep_until(std::min(next, end));
  }
  m.stopping = true;
  std::lock_guard lock(m.report_mutex);
  RogueReport r = m.report;
  if (m.run_known.load()) r.run = m.real_run.load();
  r.last_tick = m.last_tick.load();
  r.elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  return r;
}

}  // namespace mitl::rogue
