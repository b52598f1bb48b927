#pragma once
// JSON forms of the values a journal holds (docs/design.md §4, "The journal"): observations,
// decisions and their messages and reports, for the /mitl/round channel, and the decoders
// that bring them back. Decoding reports the first problem as "key: message" and never throws.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "mitl/model/message.hpp"

namespace mitl::journal_detail {

using Json = nlohmann::ordered_json;

/// Appends the JSON of `o` / `d` to `out`, written directly (a round is written at every round
/// of a run: building a JSON tree first costs several times as much).
void append_observation_json(std::string& out, const Observation& o);
void append_decision_json(std::string& out, const Decision& d);
/// Appends `s` as a JSON string (quoted, escaped; invalid UTF-8 replaced).
void append_json_string(std::string& out, std::string_view s);
/// Appends an integer.
void append_int(std::string& out, std::int64_t v);

/// The value at `j`, or nullopt with `problem` set ("observations.R1.inbox[0].seq: ...").
std::optional<Observation> observation_from(const Json& j, const std::string& key, std::string& problem);
std::optional<Decision> decision_from(const Json& j, const std::string& key, std::string& problem);

}  // namespace mitl::journal_detail
