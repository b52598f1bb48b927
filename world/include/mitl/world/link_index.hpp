#pragma once
/// \file link_index.hpp
/// The link graph of docs/design.md §2 (link.hpp's linked()) for a roster of robots, kept up to
/// date as robots move, in time proportional to the robots that move and their neighbours.
///
/// Why it is exact: a senses b only when max(|dr|, |dc|) <= a's radius in either metric
/// (Euclidean dr^2 + dc^2 <= r^2 implies |dr|, |dc| <= r), so two robots further apart than
/// floor(R) rows or columns, R the largest finite radius, are never linked. The grid is cut
/// into square buckets of side S >= max(1, floor(R)); a robot's possible partners lie in its
/// own bucket and the eight around it, and linked() itself (distance, then line of sight) is
/// asked only about those. S also grows with the grid area per robot, so the buckets number
/// about as many as the robots whatever the grid (a 4096x4096 grid with three robots does not
/// allocate sixteen million buckets). A link depends on the two positions only, so moving a
/// robot re-evaluates its pairs alone.
#include <cstddef>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/model/grid.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// Usage: place() / remove() robots as they move or leave, then refresh(), then read linked().
/// Robots are named by their position in the roster given to the constructor.
class LinkIndex {
 public:
  /// An index over `robots` (their kind and sensing radius matter) on `grid` under `metric`,
  /// every robot absent. Copies what it needs. Throws InvalidArgument for an empty grid.
  LinkIndex(const Grid& grid, SensingMetric metric, const std::vector<RobotSpec>& robots);

  [[nodiscard]] std::size_t size() const { return robots_.size(); }

  /// Robot i takes part, on cell c (moving it when it is already placed). Takes effect at the
  /// next refresh(). Throws InvalidArgument when i is not a roster index or c is off the grid.
  void place(std::size_t i, Cell c);
  /// Robot i takes no part any more (a dropped robot); no-op when absent. Takes effect at the
  /// next refresh(). Throws InvalidArgument when i is not a roster index.
  void remove(std::size_t i);
  /// Re-evaluates the pairs of every robot placed, moved or removed since the last refresh.
  void refresh();

  /// The robots linked with i, ascending, as of the last refresh(); empty when i is absent.
  /// Throws InvalidState when a change is pending (refresh() first), InvalidArgument when i is
  /// not a roster index.
  [[nodiscard]] const std::vector<std::size_t>& linked(std::size_t i) const;
  /// Whether i and j are linked (both present), as linked(i) says.
  [[nodiscard]] bool linked(std::size_t i, std::size_t j) const;
  /// The robots whose links the last refresh() may have changed: those placed, moved or
  /// removed since the refresh before, and every partner they lost or gained (unordered, no
  /// duplicates). A robot not listed has the same links as before the last refresh().
  [[nodiscard]] const std::vector<std::size_t>& touched() const { return touched_; }

 private:
  struct Member {
    RobotSpec spec;  // kind and radius; the name only for messages
    bool present = false;
    Cell cell;
    std::size_t bucket = 0;
    std::vector<std::size_t> links;  // ascending
    char state = 0;  // kClean, kPending or kDone (link_index.cpp)
  };
  [[nodiscard]] std::size_t bucket_of(Cell c) const;
  void check_index(std::size_t i, const char* what) const;
  void mark(std::size_t i);
  void unbucket(std::size_t i);

  Grid grid_;
  SensingMetric metric_;
  int side_ = 1;                 // bucket side in cells
  int bucket_rows_ = 1, bucket_cols_ = 1;
  std::vector<Member> robots_;
  std::vector<std::vector<std::size_t>> buckets_;  // robots present in each bucket, unordered
  std::vector<std::size_t> dirty_;                 // robots changed since the last refresh
  std::vector<std::size_t> touched_;               // see touched()
  std::vector<char> in_touched_;                   // membership of touched_
};

}  // namespace mitl
