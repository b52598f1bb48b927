#pragma once
/// \file replay.hpp
/// mitl-rogue's cross-run replay (issue 20). `record` listens to one run and keeps, per robot,
/// the first claim of its agent (a status with a proof that answers a world) and the world's
/// first running observation to it, with the GUID prefixes they came from, in a file.
/// `replay` then joins another run and plays them back from participants that take those very
/// prefixes (DomainParticipantQos::wire_protocol().prefix, a plain QoS field): the claims as a
/// robot's agent (matched both ways, as the world pins), the observations as the world. With
/// a reused secret, the proof scheme before issue 20 accepted both.
#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "mitl/transport/dds_config.hpp"

namespace mitl::rogue {

struct ReplayOptions {
  transport::DdsConfig dds;
  std::vector<std::string> roster;
  std::string file;                      ///< written by record, read by replay
  std::chrono::milliseconds duration{10000};
};

/// Records until options.duration has passed or `stop` is set; writes options.file. Returns
/// the summary line. Throws transport::TransportError when Fast DDS refuses, InvalidArgument
/// when the file cannot be written.
std::string record_run(const ReplayOptions& options, const std::atomic<bool>& stop);

/// Replays options.file until options.duration has passed or `stop` is set (the observations
/// every 20 ms, the claims once, latched). Prints the summary line on stdout before it deletes
/// its participants (and ends the process 3 s later should that hang), and returns it. Throws
/// InvalidArgument for a missing or malformed file.
std::string replay_run(const ReplayOptions& options, const std::atomic<bool>& stop);

}  // namespace mitl::rogue
