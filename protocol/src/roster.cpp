#include "mitl/protocol/roster.hpp"

#include "mitl/base/error.hpp"
#include "mitl/protocol/wire_limits.hpp"

namespace mitl::protocol {

Roster::Roster(std::vector<std::string> names) : names_(std::move(names)) {
  if (names_.empty()) throw InvalidArgument("roster: no robots");
  if (names_.size() > kMaxRoster) throw InvalidArgument("roster: more than 65535 robots");
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i].empty()) throw InvalidArgument("roster: empty robot name at index " + std::to_string(i));
    if (!ids_.emplace(names_[i], static_cast<std::uint16_t>(i)).second) {
      throw InvalidArgument("roster: duplicate robot name '" + names_[i] + "'");
    }
  }
}

std::optional<std::uint16_t> Roster::id(std::string_view name) const {
  auto it = ids_.find(std::string(name));
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

const std::string* Roster::name(std::uint16_t id) const {
  return id < names_.size() ? &names_[id] : nullptr;
}

std::uint16_t Roster::require_id(std::string_view name) const {
  auto id = this->id(name);
  if (!id) throw InvalidArgument("robot '" + std::string(name) + "' is not in the roster");
  return *id;
}

}  // namespace mitl::protocol
