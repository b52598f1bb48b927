#pragma once
/// \file category.hpp
/// The kinds of garbage mitl-rogue writes. Every sample it writes belongs to exactly one
/// category; the summary line counts them, and --only selects them.
#include <array>
#include <cstddef>
#include <string_view>

namespace mitl::rogue {

enum class Category : std::size_t {
  ForeignId,     ///< robot id not in the roster, or another robot's id / name in a field
  OffGrid,       ///< a cell outside the grid
  BadTick,       ///< a tick in the far past or future (with content that is invalid anyway)
  BadRun,        ///< a random run id on otherwise plausible content
  BadEnum,       ///< an out-of-range status / kind / state / command value
  Oversize,      ///< a sequence or string over its wire bound (64 entries, 4096 bytes, ...)
  BadString,     ///< a formula with an embedded NUL byte
  BadStatus,     ///< Status with the right robot id but pid 0 / a pid that is no process
  HugeFormula,   ///< a 10 MB formula inside a request (rare: one per second)
  RawRandom,     ///< payload: random bytes after a valid encapsulation header
  RawTruncated,  ///< payload: a real sample cut short
  RawHugeLength, ///< payload: a real sample with a sequence/string length set to 0x7fffffff
  RawBadBool,    ///< payload: a real sample with a boolean byte that is neither 0 nor 1
  RawBadHeader,  ///< payload: a real sample behind an encapsulation header no CDR reader knows
  RawEmpty,      ///< payload: the encapsulation header and nothing else
  ForgedWorld,   ///< a valid tick-0 observation with the sniffed run tag, from a participant that is not the world
  Count,
};

inline constexpr std::size_t kCategories = static_cast<std::size_t>(Category::Count);

/// Names as used by --only and in the summary line.
inline constexpr std::array<std::string_view, kCategories> kCategoryNames = {
    "foreign-id", "off-grid",      "bad-tick",        "bad-run",      "bad-enum",       "oversize",
    "bad-string", "bad-status",    "huge-formula",    "raw-random",   "raw-truncated",  "raw-huge-length",
    "raw-bad-bool", "raw-bad-header", "raw-empty",    "forged-world"};

[[nodiscard]] inline std::string_view name(Category c) { return kCategoryNames[static_cast<std::size_t>(c)]; }

}  // namespace mitl::rogue
