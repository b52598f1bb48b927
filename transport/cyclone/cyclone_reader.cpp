#include "cyclone_reader.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include "cyclone_string_scan.hpp"
#include "mitl.h"
#include "mitl/protocol/wire_limits.hpp"

namespace mitl::transport::cyclone {
namespace {

/// The protocol's largest serialized sample of `type` (wire_limits.hpp).
std::size_t payload_cap(const dds_topic_descriptor_t& type) {
  if (&type == &mitl_wire_Status_desc) return protocol::kMaxStatusSampleBytes;
  if (&type == &mitl_wire_Control_desc) return protocol::kMaxControlSampleBytes;
  return protocol::kMaxStreamSampleBytes;
}

}  // namespace

Take take_next(dds_entity_t reader, const dds_topic_descriptor_t& type, void* sample, dds_instance_handle_t& writer,
               const Admit& admit) {
  struct ddsi_serdata* data = nullptr;
  dds_sample_info_t info;
  if (dds_takecdr(reader, &data, 1, &info, DDS_ANY_STATE) <= 0 || !data) return Take::Empty;
  writer = info.publication_handle;
  Take result = Take::NoData;
  if (info.valid_data && admit && !admit(writer)) {
    result = Take::Unheard;
  } else if (info.valid_data && ddsi_serdata_size(data) > payload_cap(type)) {
    // Over the protocol's bound for the type: refused before it is scanned or decoded.
    result = Take::Rejected;
  } else if (info.valid_data) {
    // The received bytes as Cyclone keeps them (CDR header + data, native byte order), by
    // reference: no copy, however large the sample.
    ddsrt_iovec_t bytes;
    struct ddsi_serdata* ref = ddsi_serdata_to_ser_ref(data, 0, ddsi_serdata_size(data), &bytes);
    const StringScan scan =
        scan_strings(type.m_ops, static_cast<const unsigned char*>(bytes.iov_base), static_cast<std::size_t>(bytes.iov_len));
    ddsi_serdata_to_ser_unref(ref, &bytes);
    if (scan == StringScan::Clean && ddsi_serdata_to_sample(data, sample, nullptr, nullptr)) {
      result = Take::Sample;
    } else {
      result = Take::Rejected;
    }
  }
  ddsi_serdata_unref(data);
  return result;
}

}  // namespace mitl::transport::cyclone
