#pragma once
/// \file rogue.hpp
/// mitl-rogue's participant pair: a typed one that writes well-formed but wrong samples and a
/// raw one that writes malformed payloads under the real type names, on every robot's topics.
/// It also sniffs the world's observations and control to learn the real run id and tick, and
/// answers each real observation at once with a bad decision for that very round.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "category.hpp"
#include "mitl/transport/dds_config.hpp"
#include "mitl/protocol/wire_limits.hpp"

namespace mitl::rogue {

struct RogueOptions {
  transport::DdsConfig dds;
  /// The run's robots in scenario order (their index is the wire id).
  std::vector<std::string> roster;
  protocol::GridSize grid;
  /// How long to keep publishing.
  std::chrono::milliseconds duration{5000};
  /// One round of writes on every topic per period.
  std::chrono::milliseconds period{5};
  std::uint64_t seed = 1;
  /// Categories to write (a name of kCategoryNames or a prefix of names, e.g. "raw"); empty: all.
  std::vector<std::string> only;
  /// Size of the formula in "huge-formula" samples, and how often one is written.
  std::size_t huge_formula_bytes = 10u << 20;
  std::chrono::milliseconds huge_every{1000};
  /// History depth of the writers of those samples: how many a reliable writer keeps (and may
  /// have in flight) at once. 32 is what the run's own stream writers keep.
  int huge_depth = 32;
  /// Which topics get them: decisions (read by the world), observations (read by the agents).
  bool huge_decisions = true;
  bool huge_observations = true;
};

/// What was written.
struct RogueReport {
  std::array<std::uint64_t, kCategories> by_category{};
  std::uint64_t decisions = 0, statuses = 0, observations = 0, controls = 0;
  std::uint64_t with_real_run = 0;  ///< samples that carried the sniffed run id
  std::uint64_t reactive = 0;       ///< written the moment something was sniffed (not on the clock)
  std::uint64_t refused = 0;        ///< writes the DataWriter refused (not counted above)
  std::optional<std::uint64_t> run;  ///< the sniffed run id
  std::uint32_t last_tick = 0;       ///< latest tick seen from the world
  std::chrono::milliseconds elapsed{0};

  [[nodiscard]] std::uint64_t total() const { return decisions + statuses + observations + controls; }
};

/// The summary line: "mitl-rogue: wrote N samples ...: foreign-id=.. ...".
[[nodiscard]] std::string summary(const RogueReport& report);

class Rogue {
 public:
  /// Joins options.dds.domain_id with two participants (QoS from transport::ParticipantFactory,
  /// so that every endpoint matches the real ones) and creates every endpoint. Throws
  /// mitl::InvalidArgument for a bad roster/grid, transport::TransportError when Fast DDS refuses.
  explicit Rogue(RogueOptions options);
  /// Deletes every entity (no /dev/shm segment is left behind).
  ~Rogue();
  Rogue(const Rogue&) = delete;
  Rogue& operator=(const Rogue&) = delete;

  /// Publishes until options.duration has passed or `stop` is set (from a signal handler).
  RogueReport run(const std::atomic<bool>& stop);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace mitl::rogue
