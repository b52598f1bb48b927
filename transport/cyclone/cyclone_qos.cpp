#include "cyclone_qos.hpp"

namespace mitl::transport::cyclone {
namespace {

/// How long a reliable write may block on a full history (a stalled reader): 100 ms, as for
/// Fast DDS. The session writes from listener threads, which must not hang on one dead peer.
constexpr std::chrono::milliseconds kMaxBlocking{100};

/// What both ends of `kind` share: reliability, durability, history.
QosPtr common(TopicKind kind, std::int32_t depth) {
  QosPtr q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, to_duration(kMaxBlocking));
  dds_qset_durability(q.get(), kind == TopicKind::Stream ? DDS_DURABILITY_VOLATILE : DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

}  // namespace

dds_duration_t to_duration(std::chrono::milliseconds d) { return DDS_MSECS(d.count()); }

QosPtr writer_qos(TopicKind kind, std::chrono::milliseconds lease) {
  QosPtr q = common(kind, kind == TopicKind::Stream ? kStreamDepth : 1);
  // Asserted by Cyclone itself (participant messages every 0.8 lease, and any traffic from the
  // participant renews it at the reader); the reader side is what Fast DDS does with it.
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, to_duration(lease));
  // XCDR1 only: a writer writes with the first representation it lists, and one that offers
  // XCDR2 first is incompatible with every Fast DDS 2.9 reader (they accept XCDR1 only).
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q.get(), 1, &xcdr1);
  return q;
}

QosPtr reader_qos(TopicKind kind) {
  QosPtr q = common(kind, kStreamDepth);
  // At most kStreamDepth samples of at most the protocol's size (limits_config()). KEEP_LAST,
  // unlike the Fast DDS readers: a full KEEP_ALL Cyclone reader that is no longer taken from
  // (its session over, a rogue still writing) stalled the process's exit in dds_delete (the
  // rogue test over Cyclone: every process outlived the launch).
  dds_qset_resource_limits(q.get(), kStreamDepth, 1, kStreamDepth);
  // No requested lease (infinite accepts any writer's): as for Fast DDS readers. Cyclone still
  // reports a writer whose own lease expires (liveliness_changed); a dead peer also unmatches
  // when its participant lease expires.
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  // XCDR1 first (what Fast DDS writes), XCDR2 accepted from other Cyclone writers.
  const dds_data_representation_id_t both[] = {DDS_DATA_REPRESENTATION_XCDR1, DDS_DATA_REPRESENTATION_XCDR2};
  dds_qset_data_representation(q.get(), 2, both);
  return q;
}

}  // namespace mitl::transport::cyclone
