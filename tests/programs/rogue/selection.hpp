#pragma once
/// \file selection.hpp
/// Which variants mitl-rogue writes, from its --only selectors.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "category.hpp"
#include "malformed.hpp"

namespace mitl::rogue {

/// Index of a WireKind in per-kind arrays.
[[nodiscard]] constexpr std::size_t index(WireKind kind) { return static_cast<std::size_t>(kind); }

/// True when `c` is selected: `only` is empty, or one selector is c's name or a prefix of it
/// ending at a '-' boundary ("raw" selects every raw-* category, "bad" every bad-*).
[[nodiscard]] bool selected(const std::vector<std::string>& only, Category c);

/// The first selector that matches no category, if any.
[[nodiscard]] std::optional<std::string> unknown_selector(const std::vector<std::string>& only);

/// Selected variant indices per wire type (bad_samples.hpp) and raw categories per WireKind.
struct Selection {
  explicit Selection(const std::vector<std::string>& only);
  std::vector<std::size_t> decisions, observations, statuses, controls;
  std::array<std::vector<Category>, 4> raw;
  bool huge = false;  ///< huge-formula selected
};

}  // namespace mitl::rogue
