#pragma once
// JSON forms of the values a journal holds (docs/design.md §4, "The journal"): observations,
// decisions and their messages and reports, for the /mitl/round channel, and the decoders
// that bring them back. Decoding reports the first problem as "key: message" and never throws.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "mitl/model/message.hpp"

namespace mitl::journal_detail {

using Json = nlohmann::ordered_json;

Json observation_json(const Observation& o);
Json decision_json(const Decision& d);

/// The value at `j`, or nullopt with `problem` set ("observations.R1.inbox[0].seq: ...").
std::optional<Observation> observation_from(const Json& j, const std::string& key, std::string& problem);
std::optional<Decision> decision_from(const Json& j, const std::string& key, std::string& problem);

}  // namespace mitl::journal_detail
