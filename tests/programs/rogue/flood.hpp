#pragma once
/// \file flood.hpp
/// mitl-rogue's flood (issue 20): as many samples as a writer takes, as fast as it takes them,
/// on one topic of a run, each well-formed and plausible (the topic's robot, the sniffed run
/// tag and tick, a valid cell) but carrying one request whose formula is `bytes` long. It
/// waits for the run to show itself first (one observation of the world's), so that the flood
/// meets the run rather than an empty domain. Written with Fast DDS or with Cyclone DDS, the
/// second vendor being how an outsider who knows only idl/mitl.idl would attack.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mitl/protocol/wire_limits.hpp"
#include "mitl/transport/dds_config.hpp"

namespace mitl::rogue {

/// Which topic a flood writes: one robot's decision, observation or status topic, or control.
struct FloodTarget {
  enum class Kind { Decision, Observation, Status, Control };
  Kind kind = Kind::Decision;
  std::uint16_t robot = 0;  ///< unused for Control
};

/// "dec/R1", "obs/R2", "status/R3" or "control" against the roster; nullopt when it names no
/// topic of the run.
[[nodiscard]] std::optional<FloodTarget> parse_flood_target(const std::string& text,
                                                            const std::vector<std::string>& roster);

struct FloodOptions {
  transport::DdsConfig dds;
  std::vector<std::string> roster;
  protocol::GridSize grid;
  FloodTarget target;
  std::size_t count = 5000;        ///< samples to write
  std::size_t bytes = 64u << 10;   ///< formula length (decision and observation floods)
  /// How long to wait for the world's first observation before flooding anyway.
  std::chrono::milliseconds wait{20000};
  bool cyclone = false;            ///< write with Cyclone DDS (needs MITL_WITH_CYCLONE)
};

struct FloodReport {
  std::uint64_t written = 0;   ///< writes the writer accepted
  std::uint64_t refused = 0;   ///< writes it refused (a full history past its blocking time)
  bool run_seen = false;       ///< the flood began after an observation of the world's
  std::uint64_t run_tag = 0;   ///< the sniffed tag it wrote with (0 if none)
  std::chrono::milliseconds elapsed{0};  ///< from the first write to the last
};

/// "mitl-rogue: flood ... wrote N ... refused M ... in T ms".
[[nodiscard]] std::string summary(const FloodOptions& options, const FloodReport& report);

/// The flood with Fast DDS. Throws transport::TransportError when Fast DDS refuses.
FloodReport flood_fastdds(const FloodOptions& options, const std::atomic<bool>& stop);

/// The flood with Cyclone DDS. Throws transport::TransportError when Cyclone refuses or the
/// build has no Cyclone.
FloodReport flood_cyclone(const FloodOptions& options, const std::atomic<bool>& stop);

}  // namespace mitl::rogue
