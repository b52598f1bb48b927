#pragma once
/// \file dds_world_link.hpp
/// mitl::WorldLink over DDS (Fast DDS or Cyclone), for one agent process. No DDS header here.
/// The rules are mitl::protocol::AgentSession's; this class pairs it with a vendor's adapter.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mitl/runtime/bus.hpp"
#include "mitl/transport/dds_config.hpp"
#include "mitl/protocol/agent_session.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "mitl/protocol/wire_limits.hpp"
#include "mitl/transport/transport_error.hpp"
#include "mitl/transport/vendor.hpp"

namespace mitl::transport {

using protocol::GridSize;
using protocol::LinkEnd;
using protocol::RunSecret;

struct LinkOptions {
  /// The DDS implementation of this process.
  Vendor vendor = Vendor::FastDds;
  DdsConfig dds;
  /// Every robot of the run, in scenario order (the same list the world was given).
  std::vector<std::string> roster;
  /// This agent's robot; must be in the roster.
  std::string robot;
  /// Cells in observations must lie on this grid.
  GridSize grid;
  /// The run's secret (mitl/protocol/run_proof.hpp): follow only a world whose first
  /// observation proves it knows it, and prove to the world that we do. nullopt: follow the
  /// first world whose observation passes validation and adopt its run tag (any participant on
  /// the domain can be that world).
  std::optional<RunSecret> secret;
  /// How long next() waits for the first observation (the world may start later).
  std::chrono::milliseconds startup_timeout{10000};
  /// How long next() waits for any later observation. Must exceed the world's tick deadline:
  /// the world waits that long for the slowest robot before it publishes the next tick.
  std::chrono::milliseconds idle_timeout{10000};
  /// See protocol::AgentSessionOptions::world_timeout (0: the link ends with its world).
  std::chrono::milliseconds world_timeout{0};
};


/// Agent side of the relay pattern: reads only "mitl/obs/<robot>" (and "mitl/control"),
/// writes only "mitl/dec/<robot>" and "mitl/status/<robot>". Observations that fail
/// validation, belong to another run, or are not newer than the last one are ignored with a
/// log line. Not thread safe: one thread calls next()/reply() or serve().
class DdsWorldLink final : public WorldLink {
 public:
  /// Creates the participant and endpoints and publishes status Starting. Throws
  /// mitl::InvalidArgument for a robot not in the roster or a bad grid, TransportError when
  /// the middleware refuses.
  explicit DdsWorldLink(LinkOptions options);
  /// Publishes status Exiting, lets pending samples be acknowledged (at most 0.5 s), deletes
  /// every DDS entity.
  ~DdsWorldLink() override;
  DdsWorldLink(const DdsWorldLink&) = delete;
  DdsWorldLink& operator=(const DdsWorldLink&) = delete;

  /// See WorldLink::next. Publishes status Ready as soon as every topic of this robot is matched
  /// in both directions (protocol::AgentSession). Once it returned nullopt it always does.
  std::optional<Observation> next() override;
  /// See WorldLink::reply. Throws mitl::InvalidState before the first observation, and
  /// mitl::InvalidArgument when decision.tick is not the last observation's tick or the
  /// decision does not fit the wire (convert.hpp).
  void reply(const Decision& decision) override;

  /// See WorldLink::serve. Calls `step` on the DDS listener thread the moment a valid
  /// observation arrives and publishes its decision from there: the per-tick round then costs
  /// one thread wake-up less in every agent. Observations that arrived before serve() are served
  /// first, in order. Publishes status Ready like next(). Returns when the run ends for this
  /// robot (end_reason() says why); an exception from `step` is rethrown here (end_reason()
  /// Failed) after the link stopped calling it. Do not mix with next()/reply() afterwards.
  std::int64_t serve(const Step& step) override;

  /// Why next()/serve() returned (None while they have not).
  [[nodiscard]] LinkEnd end_reason() const;
  /// The tag of the run followed (what its samples carry; not the secret): derived from the
  /// configured secret, or adopted from the first observation once known.
  [[nodiscard]] std::optional<std::uint64_t> run_tag() const;

  /// The vendor this link speaks through.
  [[nodiscard]] Vendor vendor() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace mitl::transport
