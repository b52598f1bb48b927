#pragma once
/// \file malformed.hpp
/// Malformed payloads for every wire type: random bytes, truncated samples, huge length fields,
/// invalid booleans, unknown encapsulation headers, empty bodies. Each is built from a real
/// "carrier" sample, serialized with the generated code, whose fields hold marker values so
/// that the bytes to corrupt can be found by search instead of by hard-coded CDR offsets.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "bad_samples.hpp"
#include "category.hpp"
#include "raw_type.hpp"

namespace mitl::rogue {

/// The wire types mitl-rogue attacks (one per topic family).
enum class WireKind { Decision, Observation, Status, Control };

/// The raw categories that make sense for `kind`, in rotation order (Status and Control have
/// neither sequences, strings nor booleans to corrupt). BadString is among them: only a raw
/// payload can carry a NUL inside a string.
[[nodiscard]] std::vector<Category> raw_categories(WireKind kind);

/// A payload of category `category` (one of raw_categories(kind)) for a sample keyed with
/// c.robot. nullopt only if a marker was not found, i.e. the IDL changed under us.
[[nodiscard]] std::optional<RawSample> make_raw(WireKind kind, Category category, const Context& c);

/// A sample that is valid up to its run id and ends there: own robot, tick c.tick (Decision) or
/// c.tick + 1 (Observation), a cell on the grid, no messages. No correct reader may accept it:
/// the run id is missing. A reader that keeps the fields of the previous sample when
/// deserialization fails takes the run id of whatever it read before, i.e. the real one.
/// Decision and Observation only.
[[nodiscard]] std::optional<RawSample> truncated_before_run(WireKind kind, const Context& c);

// ---- byte surgery (exposed for reuse and clarity) ----

/// Overwrites bytes[at..at+4) with `value` little-endian. False when out of range.
bool put_u32(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint32_t value);
/// Index of the first occurrence of `pattern` at or after the 4-byte header; nullopt if none.
[[nodiscard]] std::optional<std::size_t> find(const std::vector<std::uint8_t>& bytes,
                                              const std::vector<std::uint8_t>& pattern);

}  // namespace mitl::rogue
