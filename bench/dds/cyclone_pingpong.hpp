#pragma once
/// \file cyclone_pingpong.hpp
/// The Cyclone DDS side of dds_pingpong (C API, idlc type mitl_wire_Ping). No Cyclone header
/// here: dds_pingpong.cpp includes fastddsgen's mitl.h, which must not meet idlc's.
#include <memory>
#include <string>

#include "mitl/transport/dds_config.hpp"
#include "pingpong_endpoint.hpp"

namespace mitl::bench {

/// A Cyclone participant `name` on config.domain_id (configured as the transport configures
/// its participants: config.cyclone_config, else $CYCLONEDDS_URI, else the built-in
/// configuration) with a writer on `out` and a reader on `in`, both with the QoS of the
/// transport's Stream topics (transport/cyclone/cyclone_qos.hpp: reliable, volatile, keep-last
/// 32, XCDR1). With `echo` every sample read is written back on `out` (except kPingStop).
/// Throws TransportError / InvalidArgument when Cyclone refuses.
[[nodiscard]] std::unique_ptr<PingEndpoint> make_cyclone_ping_endpoint(const transport::DdsConfig& config,
                                                                       const std::string& name, const std::string& out,
                                                                       const std::string& in, bool echo);

}  // namespace mitl::bench
