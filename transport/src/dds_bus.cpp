#include "mitl/transport/dds_bus.hpp"

#include "adapter.hpp"
#include "mitl/base/error.hpp"
#include "mitl/protocol/run_proof.hpp"
#include "mitl/protocol/world_session.hpp"

namespace mitl::transport {

struct DdsBus::Impl {
  explicit Impl(BusOptions o) : options(std::move(o)) {
    if (!vendor_available(options.vendor)) {
      throw InvalidArgument("this build has no " + to_string(options.vendor) + " transport (MITL_WITH_CYCLONE=OFF)");
    }
    adapter = options.vendor == Vendor::FastDds ? detail::make_fastdds_world(options.dds, options.roster)
                                                : detail::make_cyclone_world(options.dds, options.roster);
    protocol::WorldSessionOptions s;
    s.roster = options.roster;
    s.grid = options.grid;
    s.secret = options.secret;
    s.tick_deadline = options.tick_deadline;
    s.require_agent_proof = options.require_agent_run_id;
    s.rejoin_window = options.rejoin_window;
    s.self = adapter->self();
    session = std::make_unique<protocol::WorldSession>(std::move(s), *adapter);
    adapter->attach(*session);
    if (!options.live_tasks) return;
    protocol::TaskDeskOptions d;
    d.roster = options.roster;
    d.secret = options.secret;
    d.self = adapter->self();
    d.nonce = protocol::fresh_nonce();
    desk = std::make_unique<protocol::TaskDesk>(std::move(d), *adapter);
    adapter->attach_desk(*desk);
  }
  ~Impl() {
    // The adapter first: once it is closed no callback reaches the session.
    if (adapter) adapter->close();
  }

  BusOptions options;
  // The session is declared first so that the adapter is destroyed first, also when the
  // constructor throws half-way: no callback can then reach a destroyed session.
  std::unique_ptr<protocol::WorldSession> session;
  std::unique_ptr<protocol::TaskDesk> desk;  // before the adapter, for the same reason
  std::unique_ptr<detail::WorldAdapter> adapter;
};

std::vector<protocol::TaskDesk::Order> DdsBus::take_task_orders() {
  return impl_->desk ? impl_->desk->take() : std::vector<protocol::TaskDesk::Order>{};
}
void DdsBus::answer_task_order(const protocol::TaskDesk::Order& order, const Result<Tick, std::string>& outcome) {
  if (impl_->desk) impl_->desk->answer(order, outcome);
}

DdsBus::DdsBus(BusOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
DdsBus::~DdsBus() = default;

std::vector<std::string> DdsBus::wait_for_agents(std::chrono::milliseconds timeout) {
  return impl_->session->wait_for_agents(timeout);
}
void DdsBus::drop_before_start(const std::string& robot) { impl_->session->drop_before_start(robot); }
std::map<std::string, Decision> DdsBus::round(Tick tick, const std::map<std::string, Observation>& observations) {
  return impl_->session->round(tick, observations);
}
void DdsBus::drive(Round first, const Advance& advance) { impl_->session->drive(std::move(first), advance); }
void DdsBus::finish(Tick final_tick) { impl_->session->finish(final_tick); }
void DdsBus::replayed(Tick tick, const std::map<std::string, Observation>& observations,
                      const std::map<std::string, Decision>& decisions) {
  impl_->session->replayed(tick, observations, decisions);
}
std::vector<std::string> DdsBus::due(Tick) { return impl_->session->due(std::chrono::seconds(1)); }
std::vector<std::string> DdsBus::dropped() const { return impl_->session->dropped(); }
std::uint64_t DdsBus::run_tag() const { return impl_->session->run_tag(); }
std::optional<int> DdsBus::agent_pid(const std::string& robot) const { return impl_->session->agent_pid(robot); }
std::string DdsBus::agent_vendor(const std::string& robot) const {
  return protocol::to_string(impl_->session->agent_vendor(robot));
}
Vendor DdsBus::vendor() const { return impl_->options.vendor; }
std::vector<protocol::Rejoin> DdsBus::rejoins() const { return impl_->session->rejoins(); }

}  // namespace mitl::transport
