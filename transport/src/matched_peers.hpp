#pragma once
/// \file matched_peers.hpp
/// Which remote participants stand behind the endpoints matched with one local endpoint (private
/// to transport/). Anyone on the domain can create a writer on "mitl/dec/R1"; the world must
/// listen only to the participant that is R1's agent, and an agent only to the world. Fast DDS
/// 2.9 does not implement get_matched_publications(), so this is kept from the listener
/// callbacks, which report one match or liveliness change at a time with the remote handle.
/// Not thread safe: the owner guards it with its own mutex.
#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <map>
#include <string>

namespace mitl::transport::detail {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::InstanceHandle_t;

/// The participant (GUID prefix) of a remote endpoint or sample writer.
inline GuidPrefix_t participant_of(const InstanceHandle_t& handle) {
  return eprosima::fastrtps::rtps::iHandle2GUID(handle).guidPrefix;
}

/// A GUID prefix as text for log lines.
inline std::string to_string(const GuidPrefix_t& prefix) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char byte : prefix.value) {
    out.push_back(hex[byte >> 4]);
    out.push_back(hex[byte & 15]);
  }
  return out;
}

class MatchedPeers {
 public:
  /// A remote endpoint matched (change > 0) or unmatched (change < 0); `change` is the
  /// status's current_count_change.
  void matched(const InstanceHandle_t& remote, int change) {
    const GUID_t guid = eprosima::fastrtps::rtps::iHandle2GUID(remote);
    if (change > 0) {
      endpoints_.try_emplace(guid);
    } else if (change < 0) {
      endpoints_.erase(guid);
    }
  }

  /// A remote writer's liveliness changed (LivelinessChangedStatus: alive_count_change,
  /// not_alive_count_change, last_publication_handle).
  void liveliness(const InstanceHandle_t& remote, int alive_change, int not_alive_change) {
    auto it = endpoints_.find(eprosima::fastrtps::rtps::iHandle2GUID(remote));
    if (it == endpoints_.end()) return;
    if (alive_change > 0) {
      it->second.seen_alive = true;
      it->second.alive = true;
    } else if (not_alive_change > 0) {
      it->second.alive = false;
    }
  }

  /// Some endpoint of `peer` is matched.
  [[nodiscard]] bool has(const GuidPrefix_t& peer) const {
    for (const auto& [guid, state] : endpoints_) {
      if (guid.guidPrefix == peer) return true;
    }
    return false;
  }

  /// `peer` had its endpoint matched and now has none that is usable: every one unmatched, or
  /// every one lost its liveliness after having had it (writers only; readers never do).
  [[nodiscard]] bool gone(const GuidPrefix_t& peer) const {
    for (const auto& [guid, state] : endpoints_) {
      if (guid.guidPrefix == peer && (state.alive || !state.seen_alive)) return false;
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
  std::map<GUID_t, State> endpoints_;
};

}  // namespace mitl::transport::detail
