#include "cyclone_reader.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include "cyclone_string_scan.hpp"

namespace mitl::transport::cyclone {

Take take_next(dds_entity_t reader, const dds_topic_descriptor_t& type, void* sample, dds_instance_handle_t& writer) {
  struct ddsi_serdata* data = nullptr;
  dds_sample_info_t info;
  if (dds_takecdr(reader, &data, 1, &info, DDS_ANY_STATE) <= 0 || !data) return Take::Empty;
  writer = info.publication_handle;
  Take result = Take::NoData;
  if (info.valid_data) {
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
