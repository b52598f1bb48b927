#pragma once
/// \file cyclone_endpoint.hpp
/// What both Cyclone adapters need around their endpoints: the listener state, endpoint
/// creation, and the checks that fail at start-up rather than per sample.
#include <dds/dds.h>

#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <optional>

#include "cyclone_matched_endpoints.hpp"
#include "cyclone_reader.hpp"
#include "mitl/protocol/log.hpp"
#include "mitl/protocol/participant_id.hpp"

namespace mitl::transport::cyclone {

/// One listened-to endpoint of an adapter (what its callbacks get as `arg`, in a derived
/// struct). Cyclone runs listeners from inside dds_create_reader()/dds_create_writer() (a match
/// with a peer that is already there, its TRANSIENT_LOCAL history), but refuses every call on
/// an entity whose creation has not returned (its handle is still pending): such a callback can
/// neither take the sample nor ask for the remote GUID, and the event would be lost. So the
/// callbacks do nothing until the adapter has armed the endpoint: under `mutex` it sets `armed`
/// and catches up (the matches that exist by then, the data waiting), and from then on every
/// event of the endpoint is handled under `mutex`, in order, one at a time.
struct CycloneEndpoint {
  std::string topic;
  dds_entity_t entity = 0;  ///< 0 until created
  std::mutex mutex;
  bool armed = false;  ///< guarded by mutex
};

struct ListenerDeleter {
  void operator()(dds_listener_t* l) const { dds_delete_listener(l); }
};
/// An owned dds_listener_t. Cyclone copies it into the entity, so it may go once the entity
/// exists.
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

/// A reader of `topic` (`qos`, `listener`) on `participant`; throws TransportError (naming
/// `who`) when Cyclone refuses.
[[nodiscard]] dds_entity_t make_reader(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* qos,
                                       const dds_listener_t* listener, const std::string& who);
/// A writer, as make_reader().
[[nodiscard]] dds_entity_t make_writer(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* qos,
                                       const dds_listener_t* listener, const std::string& who);

/// The remote endpoints matched with `local` at this moment: writers when `local` is a reader,
/// readers when it is a writer. Empty when Cyclone refuses.
[[nodiscard]] std::vector<dds_instance_handle_t> matched_now(dds_entity_t local, bool local_is_reader);

/// Removes the listener of `entity` (0: none), waiting for its callbacks in progress: after
/// this none runs into the adapter. Cyclone waits unless called from one of those callbacks.
void detach_listener(dds_entity_t entity);

/// Throws TransportError unless the string scan (cyclone_string_scan.hpp) covers every
/// construct of `type`: an IDL change it does not know must fail at start-up, not drop every
/// sample of a run.
void require_scannable(const dds_topic_descriptor_t& type);

/// The participant that wrote what take_next() returned as `t` on `e`, known to `guids`;
/// nullopt (logged, rate-limited) unless it is a sample to hand on to the session.
[[nodiscard]] std::optional<protocol::ParticipantId> sender(MatchedEndpoints& guids, const CycloneEndpoint& e,
                                                          dds_instance_handle_t writer, Take t);

/// Logs an event of a remote endpoint (`what`: "writer", "reader") that vanished before its
/// GUID could be read.
void log_unknown(const CycloneEndpoint& e, const char* what);

/// Runs the body `f` of a Cyclone listener callback. An exception must not unwind through
/// Cyclone's C frames (that ends the process); it is logged instead, naming `what`.
template <class F>
void guarded(const char* what, F&& f) noexcept {
  try {
    f();
  } catch (const std::exception& e) {
    protocol::log_limited(std::string("cyclone-callback-") + what,
                          std::string("Cyclone listener (") + what + ") failed: " + e.what());
  } catch (...) {
    protocol::log_limited(std::string("cyclone-callback-") + what, std::string("Cyclone listener (") + what + ") failed");
  }
}

}  // namespace mitl::transport::cyclone
