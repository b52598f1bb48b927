#pragma once
/// \file cyclone_qos.hpp
/// The QoS of the run's endpoints in Cyclone DDS terms. It must equal on the wire what
/// transport/fastdds/participant_factory.cpp gives Fast DDS endpoints, or the vendors do not
/// match: RELIABLE everywhere, VOLATILE streams and a TRANSIENT_LOCAL status, writers with
/// AUTOMATIC liveliness and the run's lease, readers requesting none, XCDR1 data.
#include <dds/dds.h>

#include <chrono>
#include <memory>

namespace mitl::transport::cyclone {

/// What an endpoint's topic needs (the same split as Fast DDS's TopicKind).
enum class TopicKind {
  /// Observations, decisions, control: RELIABLE, VOLATILE (a re-matched reader must not get old
  /// rounds replayed), KEEP_LAST 32. Lockstep keeps at most two samples in flight per topic.
  Stream,
  /// Agent status: RELIABLE, TRANSIENT_LOCAL; the writer keeps its latest sample for a
  /// late-joining world, the reader 32 (anyone may write on the topic, and a burst from a rogue
  /// writer must not push an agent's Ready out before the listener took it).
  Latched,
};

/// History depth of streams at both ends, and of the status at the reader.
inline constexpr std::int32_t kStreamDepth = 32;

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
/// An owned dds_qos_t.
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// `d` as a Cyclone duration (nanoseconds).
[[nodiscard]] dds_duration_t to_duration(std::chrono::milliseconds d);

/// Writer QoS for `kind`; `lease` is its AUTOMATIC liveliness lease (DdsConfig::lease).
[[nodiscard]] QosPtr writer_qos(TopicKind kind, std::chrono::milliseconds lease);
/// Reader QoS for `kind`, compatible with writer_qos() of the same kind and with the Fast DDS
/// writers of that topic.
[[nodiscard]] QosPtr reader_qos(TopicKind kind);

}  // namespace mitl::transport::cyclone
