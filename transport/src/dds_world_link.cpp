#include "mitl/transport/dds_world_link.hpp"

#include <unistd.h>

#include "adapter.hpp"
#include "mitl/base/error.hpp"

namespace mitl::transport {

struct DdsWorldLink::Impl {
  explicit Impl(LinkOptions o) : options(std::move(o)) {
    if (!vendor_available(options.vendor)) {
      throw InvalidArgument("this build has no " + to_string(options.vendor) + " transport (MITL_WITH_CYCLONE=OFF)");
    }
    adapter = options.vendor == Vendor::FastDds ? detail::make_fastdds_agent(options.dds, options.roster, options.robot)
                                                : detail::make_cyclone_agent(options.dds, options.roster, options.robot);
    protocol::AgentSessionOptions s;
    s.roster = options.roster;
    s.robot = options.robot;
    s.grid = options.grid;
    s.secret = options.secret;
    s.startup_timeout = options.startup_timeout;
    s.idle_timeout = options.idle_timeout;
    s.world_timeout = options.world_timeout;
    s.self = adapter->self();
    s.pid = static_cast<int>(::getpid());
    s.vendor = options.vendor == Vendor::FastDds ? protocol::VendorCode::FastDds : protocol::VendorCode::Cyclone;
    session = std::make_unique<protocol::AgentSession>(std::move(s), *adapter);
    adapter->attach(*session);
    session->start();
  }
  ~Impl() {
    if (!adapter) return;
    session->close();
    // Give the last decision and the exit status a chance to be acknowledged: deleting a
    // writer drops whatever it has not delivered yet.
    adapter->flush(std::chrono::milliseconds(250));
    adapter->close();
  }

  LinkOptions options;
  // The session is declared first so that the adapter is destroyed first, also when the
  // constructor throws half-way: no callback can then reach a destroyed session.
  std::unique_ptr<protocol::AgentSession> session;
  std::unique_ptr<detail::AgentAdapter> adapter;
};

DdsWorldLink::DdsWorldLink(LinkOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
DdsWorldLink::~DdsWorldLink() = default;

std::optional<Observation> DdsWorldLink::next() { return impl_->session->next(); }
void DdsWorldLink::reply(const Decision& decision) { impl_->session->reply(decision); }
std::int64_t DdsWorldLink::serve(const Step& step) { return impl_->session->serve(step); }
LinkEnd DdsWorldLink::end_reason() const { return impl_->session->end_reason(); }
std::optional<std::uint64_t> DdsWorldLink::run_tag() const { return impl_->session->run_tag(); }
Vendor DdsWorldLink::vendor() const { return impl_->options.vendor; }

}  // namespace mitl::transport
