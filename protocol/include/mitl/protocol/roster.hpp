#pragma once
/// \file roster.hpp
/// Robot names <-> the uint16 ids used on the wire (index into the scenario roster).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace mitl::protocol {

/// Immutable, ordered list of robot names. Id i names robot names()[i]; every process of a run
/// must be given the same roster (same order), or ids mean different robots.
class Roster {
 public:
  /// Throws mitl::InvalidArgument on an empty list, an empty or duplicate name, or more than
  /// kMaxRoster names.
  explicit Roster(std::vector<std::string> names);

  /// The id of `name`, nullopt when it is not in the roster.
  [[nodiscard]] std::optional<std::uint16_t> id(std::string_view name) const;
  /// The name of `id`, nullptr when the id is out of range.
  [[nodiscard]] const std::string* name(std::uint16_t id) const;
  /// Like id() but throws mitl::InvalidArgument for an unknown name (outbound, trusted data).
  [[nodiscard]] std::uint16_t require_id(std::string_view name) const;

  [[nodiscard]] std::size_t size() const { return names_.size(); }
  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::uint16_t> ids_;
};

}  // namespace mitl::protocol
