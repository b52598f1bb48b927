#pragma once
/// \file bad_samples.hpp
/// Well-formed samples of the real wire types whose content is wrong. Invariant: a sample that
/// carries the real (sniffed) run id and the topic's own robot id always holds at least one
/// field that is invalid whatever the tick (off the grid, over a bound, a foreign sender, an
/// unknown enum value, or a tick in the past for Ended/Dropped/End), so that no correct
/// receiver may ever act on it. Only "bad-run" samples are otherwise plausible, and they never
/// carry the real run id. The exception is forged_world(): valid in every field, it is wrong
/// only in who sends it.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>

#include "category.hpp"
#include "mitl.h"
#include "mitl/protocol/wire_limits.hpp"

namespace mitl::rogue {

/// What a variant needs to know to be wrong in a targeted way.
struct Context {
  std::uint16_t robot = 0;        ///< the robot whose topic is written
  std::uint16_t other = 0;        ///< another robot of the roster (== robot when it has one)
  protocol::GridSize grid;
  std::optional<std::uint64_t> run;  ///< the real run id, once sniffed
  std::uint32_t tick = 0;          ///< latest tick the world was seen at (0 before)
  std::uint32_t pid = 0;           ///< a plausible pid (the rogue's own)
  std::vector<std::uint8_t> proof; ///< the robot's agent's proof of run, once sniffed (replayed)
  std::mt19937_64* rng = nullptr;
};

/// One bad sample and what it is.
template <class T>
struct Bad {
  T sample;
  Category category;
  bool real_run = false;  ///< it carries the sniffed run id
};

/// Number of variants per type; variant i is built by the matching bad_*() call.
[[nodiscard]] std::size_t decision_variants();
[[nodiscard]] std::size_t observation_variants();
[[nodiscard]] std::size_t status_variants();
[[nodiscard]] std::size_t control_variants();

/// Category of variant i, without building it (for --only).
[[nodiscard]] Category decision_category(std::size_t i);
[[nodiscard]] Category observation_category(std::size_t i);
[[nodiscard]] Category status_category(std::size_t i);
[[nodiscard]] Category control_category(std::size_t i);

/// Variant i (0 <= i < *_variants()). Decisions are stamped with c.tick (the open round, when
/// the rogue reacts to an observation); observations with c.tick + 1000 unless the variant is
/// about the tick, so that they pass the receiver's "not older than the last one" check and
/// reach validation.
[[nodiscard]] Bad<mitl_wire::Decision> bad_decision(std::size_t i, const Context& c);
[[nodiscard]] Bad<mitl_wire::Observation> bad_observation(std::size_t i, const Context& c);
[[nodiscard]] Bad<mitl_wire::Status> bad_status(std::size_t i, const Context& c);
[[nodiscard]] Bad<mitl_wire::Control> bad_control(std::size_t i, const Context& c);

/// A claim to be the agent of c.robot (state Ready or Running, the real run id once sniffed)
/// with a pid no process has: 0, 0xffffffff or 0x80000000 (negative as an int). Written after
/// every rotation sample on a status topic, so that it is the one a latched (TRANSIENT_LOCAL)
/// writer replays to a world that matches it late. Category BadStatus.
[[nodiscard]] Bad<mitl_wire::Status> bad_claim(const Context& c);

/// An observation for c.robot at tick 0 that is valid in every field, with the run tag once
/// sniffed and no proof: what the world is about to send. Written the moment Control{Start}
/// shows the run tag, it races the world's own first observation; an agent told the run's
/// secret must refuse it for lack of the world's proof, or it would follow the rogue. Category
/// ForgedWorld.
[[nodiscard]] Bad<mitl_wire::Observation> forged_world(const Context& c);

/// Marker that make_raw(BadString) replaces by a NUL byte in the serialized carrier.
inline constexpr char kNulMark = '#';

/// Carriers of the embedded-NUL attack: one message with two requests, the first with
/// kFormula + kNulMark, the second from an unknown origin. Once the mark is a NUL, a receiver
/// must reject the first request; should the NUL ever be lost, the second still is invalid.
[[nodiscard]] Bad<mitl_wire::Decision> nul_carrier_decision(const Context& c);
[[nodiscard]] Bad<mitl_wire::Observation> nul_carrier_observation(const Context& c);

/// A decision / observation whose one request holds a formula of `bytes` bytes (10 MB in the
/// rogue), with the real run id when known and an otherwise valid header.
[[nodiscard]] Bad<mitl_wire::Decision> huge_formula_decision(const Context& c, std::size_t bytes);
[[nodiscard]] Bad<mitl_wire::Observation> huge_formula_observation(const Context& c, std::size_t bytes);

}  // namespace mitl::rogue
