#pragma once
/// \file adapter.hpp
/// What a DDS vendor's adapter provides (private to transport/; no DDS header here). An adapter
/// owns one participant and the run's endpoints: it creates them with the run's QoS, validates
/// nothing itself beyond deserialization, copies every sample between its generated types and
/// mitl::protocol::wire, and forwards every listener callback to the session it is attached
/// to. All the rules live in protocol/ (WorldSession, AgentSession), the same for every vendor.
///
/// Life cycle: construct (participant only) -> attach(session) (endpoints; callbacks flow) ->
/// ... -> close() (listeners detached, every entity deleted; no callback runs afterwards).
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "mitl/protocol/agent_session.hpp"
#include "mitl/protocol/participant_id.hpp"
#include "mitl/protocol/task_desk.hpp"
#include "mitl/protocol/world_session.hpp"
#include "mitl/transport/dds_config.hpp"

namespace mitl::transport::detail {

/// The world's participant: per robot R a writer of "mitl/obs/R" and readers of "mitl/dec/R"
/// and "mitl/status/R"; one writer of "mitl/control".
class WorldAdapter : public protocol::WorldWire, public protocol::TaskDeskWire {
 public:
  /// The GUID prefix of this adapter's participant.
  [[nodiscard]] virtual protocol::ParticipantId self() const = 0;
  /// Creates every endpoint; from now on listener callbacks call `session`'s on_*() methods.
  /// Throws TransportError when the middleware refuses.
  virtual void attach(protocol::WorldSession& session) = 0;
  /// Creates the live-task endpoints (a reader of "mitl/task", a writer of "mitl/task_reply")
  /// and hands every order to `desk`, which must outlive the adapter's close(). After attach().
  virtual void attach_desk(protocol::TaskDesk& desk) = 0;
  /// Detaches the listeners and deletes every entity. Idempotent.
  virtual void close() = 0;
};

/// One agent's participant: a reader of "mitl/obs/R" and of "mitl/control", a writer of
/// "mitl/dec/R" and of "mitl/status/R" (latched).
class AgentAdapter : public protocol::AgentWire {
 public:
  [[nodiscard]] virtual protocol::ParticipantId self() const = 0;
  virtual void attach(protocol::AgentSession& session) = 0;
  /// Waits at most `timeout` for what the writers published to be acknowledged (before close,
  /// so that the last decision and the Exiting status are not dropped with the writers).
  virtual void flush(std::chrono::milliseconds timeout) = 0;
  virtual void close() = 0;
};

/// Adapters per vendor. `roster` is the run's robot list (topic names); `robot` the agent's.
/// Throw TransportError when the middleware refuses, mitl::InvalidArgument for a bad config.
std::unique_ptr<WorldAdapter> make_fastdds_world(const DdsConfig& config, const std::vector<std::string>& roster);
std::unique_ptr<AgentAdapter> make_fastdds_agent(const DdsConfig& config, const std::vector<std::string>& roster,
                                                 const std::string& robot);
std::unique_ptr<WorldAdapter> make_cyclone_world(const DdsConfig& config, const std::vector<std::string>& roster);
std::unique_ptr<AgentAdapter> make_cyclone_agent(const DdsConfig& config, const std::vector<std::string>& roster,
                                                 const std::string& robot);

}  // namespace mitl::transport::detail
