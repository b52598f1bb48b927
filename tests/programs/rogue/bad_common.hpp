#pragma once
/// \file bad_common.hpp
/// Helpers shared by the bad_*.cpp variant tables (private to the rogue).
#include <climits>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "bad_samples.hpp"

namespace mitl::rogue::detail {

inline constexpr std::uint16_t kNotARobot = 999;      ///< an id no roster of ours reaches
inline constexpr std::uint16_t kMaxId = 65535;        ///< the largest wire id
inline constexpr std::uint32_t kMaxTick = UINT32_MAX; ///< the largest wire tick

/// One of 32 ids past the roster: each distinct key is a reader instance of its own, and a
/// DDS reader holds a bounded number of instances (Fast DDS default: 10).
inline std::uint16_t stranger(const Context& c) {
  return static_cast<std::uint16_t>(kNotARobot + 1 + (*c.rng)() % 32);
}

/// One variant of a table: its category and how to build it.
template <class T>
struct Variant {
  Category category;
  T (*make)(const Context&);
};

/// The real run id when sniffed, otherwise a random one.
inline std::uint64_t run_or_random(const Context& c) { return c.run ? *c.run : (*c.rng)(); }

/// A random run id that is certainly not the real one.
inline std::uint64_t wrong_run(const Context& c) {
  std::uint64_t r = (*c.rng)();
  while (c.run && r == *c.run) r = (*c.rng)();
  return r;
}

inline mitl_wire::WireCell cell(std::int32_t row, std::int32_t col) {
  mitl_wire::WireCell w;
  w.row(row);
  w.col(col);
  return w;
}

/// A cell that lies on the grid (its centre).
inline mitl_wire::WireCell on_grid(const Context& c) { return cell(c.grid.rows / 2, c.grid.cols / 2); }

/// A valid-looking Requests message from `sender` to `recipient` with one request.
inline mitl_wire::WireRadio radio(std::uint16_t sender, std::uint16_t recipient, const std::string& formula) {
  mitl_wire::WireRadio r;
  r.sender(sender);
  r.recipient(recipient);
  r.seq(4242);
  r.kind(1);
  mitl_wire::WireRequest q;
  q.origin(sender);
  q.target(recipient);
  q.formula(formula);
  r.requests().push_back(q);
  r.accepted().push_back(true);
  return r;
}

/// A plausible formula of the fragment.
inline const std::string kFormula = "F[0,5] R1@(1,1)";
/// kFormula with kNulMark appended; the raw writer turns the mark into a NUL byte (a typed
/// std::string cannot carry one: fastcdr serializes it with strlen()).
inline const std::string kNulFormula = kFormula + kNulMark;

template <class T>
Bad<T> finish(const Context& c, Category category, T sample) {
  bool real = false;
  if constexpr (std::is_same_v<T, mitl_wire::Status>) {
    real = !c.proof.empty() && sample.proof() == c.proof;  // a replayed proof of run
  } else {
    real = c.run && sample.run_id() == *c.run;
  }
  return {std::move(sample), category, real};
}

}  // namespace mitl::rogue::detail
