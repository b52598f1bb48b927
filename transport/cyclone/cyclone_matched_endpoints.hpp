#pragma once
/// \file cyclone_matched_endpoints.hpp
/// The GUIDs behind Cyclone's instance handles of remote endpoints, and which matches the
/// session has been told of. Cyclone reports matches, liveliness changes and samples with a
/// handle (last_publication_handle, publication_handle) that means nothing outside the process;
/// the sessions need the RTPS GUID, the same bytes Fast DDS sees. dds_get_matched_publication_data()
/// answers only while the endpoint is matched, so the GUID is read at match time and kept for the
/// unmatch and for samples still being taken afterwards. A match may be learnt twice (from its
/// listener callback and from the scan of the matches that happened while the endpoint was
/// being created, see CycloneEndpoint); it is reported once. Thread safe.
#include <dds/dds.h>

#include <cstddef>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <utility>

#include "mitl/protocol/participant_id.hpp"

namespace mitl::transport::cyclone {

class MatchedEndpoints {
 public:
  /// Which side the remote endpoint is.
  enum class Remote { Writer, Reader };

  /// Our endpoint `local` matched (change > 0) or unmatched (change < 0) the remote endpoint
  /// `remote` (a writer when `local` is a reader, and vice versa). Returns its GUID when the
  /// session is to be told: a match not reported yet, an unmatch of a reported match. nullopt
  /// otherwise, and when the GUID cannot be had: the endpoint disappeared before it could be
  /// asked at match time (then its unmatch is not reported either, so the two stay consistent).
  std::optional<protocol::EndpointId> matched(dds_entity_t local, dds_instance_handle_t remote, Remote side,
                                              int change);

  /// The GUID of writer `handle` matched with `reader` (liveliness changes, samples). nullopt
  /// when Cyclone no longer knows it and it was never seen matched.
  std::optional<protocol::EndpointId> writer(dds_entity_t reader, dds_instance_handle_t handle);

 private:
  using Key = std::pair<dds_entity_t, dds_instance_handle_t>;
  struct Entry {
    protocol::EndpointId guid;
    bool matched = false;  ///< reported to the session; false: kept (retired) for late samples
  };

  /// Remembers `key` as retired, forgetting the oldest retired entry beyond the bound. Needs
  /// mutex_.
  void retire(const Key& key);

  std::mutex mutex_;
  std::map<Key, Entry> entries_;
  /// Unmatched entries, oldest first: bounds what a participant creating and deleting
  /// endpoints forever makes us store.
  std::deque<Key> retired_;
};

}  // namespace mitl::transport::cyclone
