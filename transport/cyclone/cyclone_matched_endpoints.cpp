#include "cyclone_matched_endpoints.hpp"

#include <cstring>

namespace mitl::transport::cyclone {
namespace {

/// Unmatched endpoints remembered for samples of theirs still in a reader's cache.
constexpr std::size_t kMaxRetired = 256;

/// Asks Cyclone for the GUID of `remote`, matched with `local`. Called without our mutex: it
/// takes Cyclone's locks, which Cyclone may hold while it runs a listener that wants ours.
std::optional<protocol::EndpointId> lookup(dds_entity_t local, dds_instance_handle_t remote,
                                           MatchedEndpoints::Remote side) {
  dds_builtintopic_endpoint_t* e = side == MatchedEndpoints::Remote::Writer
                                       ? dds_get_matched_publication_data(local, remote)
                                       : dds_get_matched_subscription_data(local, remote);
  if (!e) return std::nullopt;
  protocol::EndpointId id;
  // dds_guid_t is in network (RTPS wire) byte order: prefix, then entity id.
  static_assert(sizeof(e->key.v) == sizeof(id.bytes));
  std::memcpy(id.bytes.data(), e->key.v, sizeof(id.bytes));
  dds_builtintopic_free_endpoint(e);
  return id;
}

}  // namespace

std::optional<protocol::EndpointId> MatchedEndpoints::matched(dds_entity_t local, dds_instance_handle_t remote,
                                                              Remote side, int change) {
  const Key key{local, remote};
  if (change > 0) {
    std::optional<protocol::EndpointId> guid;
    {
      std::lock_guard lock(mutex_);
      if (auto it = entries_.find(key); it != entries_.end()) {
        if (it->second.matched) return std::nullopt;  // already reported
        guid = it->second.guid;
      }
    }
    if (!guid) guid = lookup(local, remote, side);
    if (!guid) return std::nullopt;
    std::lock_guard lock(mutex_);
    Entry& e = entries_[key];
    if (e.matched) return std::nullopt;  // reported meanwhile by another thread
    e.guid = *guid;
    e.matched = true;
    return guid;
  }
  if (change == 0) return std::nullopt;
  std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end() || !it->second.matched) return std::nullopt;
  it->second.matched = false;
  const protocol::EndpointId guid = it->second.guid;
  retire(key);
  return guid;
}

std::optional<protocol::EndpointId> MatchedEndpoints::writer(dds_entity_t reader, dds_instance_handle_t handle) {
  const Key key{reader, handle};
  {
    std::lock_guard lock(mutex_);
    if (auto it = entries_.find(key); it != entries_.end()) return it->second.guid;
  }
  // A sample or liveliness change can be reported on another thread before the match that
  // precedes it (Cyclone reports each where it happens): ask Cyclone directly.
  const std::optional<protocol::EndpointId> guid = lookup(reader, handle, Remote::Writer);
  if (!guid) return std::nullopt;
  std::lock_guard lock(mutex_);
  if (entries_.emplace(key, Entry{*guid, false}).second) retire(key);  // marked when its match is reported
  return guid;
}

void MatchedEndpoints::retire(const Key& key) {
  retired_.push_back(key);
  while (retired_.size() > kMaxRetired) {
    const Key old = retired_.front();
    retired_.pop_front();
    // Only if it is still unmatched: it may have matched again since it was retired.
    if (auto it = entries_.find(old); it != entries_.end() && !it->second.matched) entries_.erase(it);
  }
}

}  // namespace mitl::transport::cyclone
