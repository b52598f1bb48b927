// The bucketed link graph of link_index.hpp: only pairs in neighbouring buckets reach linked().
#include "mitl/world/link_index.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mitl/base/error.hpp"
#include "mitl/model/link.hpp"

namespace mitl {
namespace {

/// floor(r) for the radii that can sense something: 0 for negative or NaN ones (they sense
/// nothing, linked() says so itself), `cap` for those at least that large (infinity included).
long long reach_of(double r, long long cap) {
  if (!(r >= 0)) return 0;
  if (r >= static_cast<double>(cap)) return cap;
  return static_cast<long long>(std::floor(r));
}

void insert_sorted(std::vector<std::size_t>& v, std::size_t x) { v.insert(std::lower_bound(v.begin(), v.end(), x), x); }

void erase_sorted(std::vector<std::size_t>& v, std::size_t x) {
  auto it = std::lower_bound(v.begin(), v.end(), x);
  if (it != v.end() && *it == x) v.erase(it);
}

// Member::state: unchanged, changed since the last refresh(), or changed and its pairs evaluated.
enum : char { kClean = 0, kPending = 1, kDone = 2 };

}  // namespace

LinkIndex::LinkIndex(const Grid& grid, SensingMetric metric, const std::vector<RobotSpec>& robots)
    : grid_(grid), metric_(metric) {
  const long long extent = std::max(grid_.rows(), grid_.cols());
  long long side = 1;
  for (const RobotSpec& r : robots) {
    side = std::max(side, reach_of(r.sensing_radius, extent));
    robots_.push_back(Member{r, false, Cell{}, 0, {}, kClean});
  }
  // Buckets no smaller than the grid area per robot: about as many buckets as robots.
  const double area_per_robot = static_cast<double>(grid_.size()) / static_cast<double>(std::max<std::size_t>(1, robots.size()));
  side = std::max(side, static_cast<long long>(std::ceil(std::sqrt(area_per_robot))));
  side_ = static_cast<int>(std::min(side, extent));
  bucket_rows_ = (grid_.rows() + side_ - 1) / side_;
  bucket_cols_ = (grid_.cols() + side_ - 1) / side_;
  buckets_.resize(static_cast<std::size_t>(bucket_rows_) * static_cast<std::size_t>(bucket_cols_));
}

std::size_t LinkIndex::bucket_of(Cell c) const {
  return static_cast<std::size_t>(c.row / side_) * static_cast<std::size_t>(bucket_cols_) +
         static_cast<std::size_t>(c.col / side_);
}

void LinkIndex::check_index(std::size_t i, const char* what) const {
  if (i >= robots_.size())
    throw InvalidArgument(std::string("LinkIndex::") + what + ": robot index " + std::to_string(i) + " of " +
                          std::to_string(robots_.size()));
}

void LinkIndex::mark(std::size_t i) {
  if (robots_[i].state != kClean) return;
  robots_[i].state = kPending;
  dirty_.push_back(i);
}

void LinkIndex::unbucket(std::size_t i) {
  std::vector<std::size_t>& b = buckets_[robots_[i].bucket];
  *std::find(b.begin(), b.end(), i) = b.back();
  b.pop_back();
}

void LinkIndex::place(std::size_t i, Cell c) {
  check_index(i, "place");
  if (!grid_.in_bounds(c))
    throw InvalidArgument("LinkIndex::place: " + robots_[i].spec.name + " on " + to_string(c) + ", off the grid");
  Member& m = robots_[i];
  if (m.present && m.cell == c) return;
  if (m.present) unbucket(i);
  m.present = true;
  m.cell = c;
  m.bucket = bucket_of(c);
  buckets_[m.bucket].push_back(i);
  mark(i);
}

void LinkIndex::remove(std::size_t i) {
  check_index(i, "remove");
  if (!robots_[i].present) return;
  unbucket(i);
  robots_[i].present = false;
  mark(i);
}

void LinkIndex::refresh() {
  for (std::size_t i : touched_) in_touched_[i] = 0;
  touched_.clear();
  in_touched_.resize(robots_.size(), 0);
  auto touch = [&](std::size_t i) {
    if (in_touched_[i]) return;
    in_touched_[i] = 1;
    touched_.push_back(i);
  };
  // Forget every pair of a changed robot; pairs of two unchanged robots stay as they are.
  for (std::size_t i : dirty_) {
    touch(i);
    for (std::size_t j : robots_[i].links) {
      touch(j);
      if (robots_[j].state == kClean) erase_sorted(robots_[j].links, i);
    }
    robots_[i].links.clear();
  }
  for (std::size_t i : dirty_) {
    Member& a = robots_[i];
    a.state = kDone;
    if (!a.present) continue;
    const int br = a.cell.row / side_, bc = a.cell.col / side_;
    for (int r = std::max(0, br - 1); r <= std::min(bucket_rows_ - 1, br + 1); ++r) {
      for (int c = std::max(0, bc - 1); c <= std::min(bucket_cols_ - 1, bc + 1); ++c) {
        for (std::size_t j : buckets_[static_cast<std::size_t>(r) * static_cast<std::size_t>(bucket_cols_) +
                                      static_cast<std::size_t>(c)]) {
          // A pair of two changed robots is evaluated once, by whichever comes first.
          if (j == i || robots_[j].state == kDone) continue;
          const Member& b = robots_[j];
          if (!mitl::linked(grid_, a.spec, a.cell, b.spec, b.cell, metric_)) continue;
          insert_sorted(a.links, j);
          insert_sorted(robots_[j].links, i);
          touch(j);
        }
      }
    }
  }
  for (std::size_t i : dirty_) robots_[i].state = kClean;
  dirty_.clear();
}

const std::vector<std::size_t>& LinkIndex::linked(std::size_t i) const {
  check_index(i, "linked");
  if (!dirty_.empty()) throw InvalidState("LinkIndex::linked: changes pending, call refresh() first");
  return robots_[i].links;
}

bool LinkIndex::linked(std::size_t i, std::size_t j) const {
  check_index(j, "linked");
  const std::vector<std::size_t>& l = linked(i);
  return std::binary_search(l.begin(), l.end(), j);
}

}  // namespace mitl
