#pragma once
/// \file matched_peers.hpp
/// Which remote participants stand behind the endpoints matched with one local endpoint.
/// Anyone on the domain can create a writer on "mitl/dec/R1"; the world must listen only to the
/// participant that is R1's agent, and an agent only to the world. Kept from the adapters'
/// match and liveliness callbacks, which report one change at a time with the remote endpoint.
/// Not thread safe: the sessions guard it with their own mutex.
#include <map>

#include "mitl/protocol/participant_id.hpp"

namespace mitl::protocol {

class MatchedPeers {
 public:
  /// A remote endpoint matched (change > 0) or unmatched (change < 0).
  void matched(const EndpointId& remote, int change) {
    if (change > 0) {
      endpoints_.try_emplace(remote);
    } else if (change < 0) {
      endpoints_.erase(remote);
    }
  }

  /// A matched remote writer's liveliness changed (the status's alive and not-alive count
  /// changes). Unknown endpoints are ignored.
  void liveliness(const EndpointId& remote, int alive_change, int not_alive_change) {
    auto it = endpoints_.find(remote);
    if (it == endpoints_.end()) return;
    if (alive_change > 0) {
      it->second.seen_alive = true;
      it->second.alive = true;
    } else if (not_alive_change > 0) {
      it->second.alive = false;
    }
  }

  /// Some endpoint of `peer` is matched.
  [[nodiscard]] bool has(const ParticipantId& peer) const {
    for (const auto& [id, state] : endpoints_) {
      if (id.participant() == peer) return true;
    }
    return false;
  }

  /// `peer` has no usable endpoint: every one unmatched, or every one lost its liveliness after
  /// having had it (writers only; readers never report liveliness).
  [[nodiscard]] bool gone(const ParticipantId& peer) const {
    for (const auto& [id, state] : endpoints_) {
      if (id.participant() == peer && (state.alive || !state.seen_alive)) return false;
    }
    return true;
  }

  /// Number of matched remote endpoints, whoever they belong to.
  [[nodiscard]] int count() const { return static_cast<int>(endpoints_.size()); }

 private:
  struct State {
    bool seen_alive = false;
    bool alive = false;
  };
  std::map<EndpointId, State> endpoints_;
};

}  // namespace mitl::protocol
