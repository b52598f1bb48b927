#include "mitl/model/timed_path.hpp"

#include <algorithm>
#include <cassert>
#include <iterator>
#include <limits>
#include <string>

#include "mitl/base/error.hpp"

namespace mitl {

TimedPath::TimedPath(const std::vector<Cell>& dense) {
  for (Cell c : dense) push_back(c);
}

TimedPath::TimedPath(std::initializer_list<Cell> dense) {
  for (Cell c : dense) push_back(c);
}

void TimedPath::push_back(Cell c) {
  if (changes_.empty() || changes_.back().cell != c) changes_.push_back({ticks_, c});
  ++ticks_;
}

void TimedPath::append(Tick tick, Cell c) {
  if (tick == std::numeric_limits<Tick>::max()) throw InvalidArgument("TimedPath::append: tick overflows the path length");
  if (tick < ticks_)
    throw InvalidArgument("TimedPath::append: tick " + std::to_string(tick) + " is before the end of the path (" +
                          std::to_string(ticks_) + " ticks)");
  if (changes_.empty() && tick != 0)
    throw InvalidArgument("TimedPath::append: an empty path starts at tick 0, not " + std::to_string(tick));
  if (changes_.empty() || changes_.back().cell != c) changes_.push_back({tick, c});
  ticks_ = tick + 1;
}

void TimedPath::extend(Tick ticks) {
  if (changes_.empty()) throw InvalidArgument("TimedPath::extend: the path is empty, there is no cell to hold");
  if (ticks < ticks_)
    throw InvalidArgument("TimedPath::extend: " + std::to_string(ticks) + " ticks is shorter than the path (" +
                          std::to_string(ticks_) + ")");
  ticks_ = ticks;
}

Cell TimedPath::operator[](std::size_t k) const {
  assert(k < size());
  // The last change at or before k: the first change after it, minus one.
  const auto after = std::upper_bound(changes_.begin(), changes_.end(), static_cast<Tick>(k),
                                      [](Tick t, const Change& ch) { return t < ch.tick; });
  return std::prev(after)->cell;
}

Cell TimedPath::at(Tick t) const {
  if (t < 0 || t >= ticks_)
    throw InvalidArgument("TimedPath::at: tick " + std::to_string(t) + " is outside the path (ticks 0.." +
                          std::to_string(ticks_ - 1) + ")");
  return (*this)[static_cast<std::size_t>(t)];
}

Cell TimedPath::front() const {
  if (changes_.empty()) throw InvalidState("TimedPath::front: the path is empty");
  return changes_.front().cell;
}

Cell TimedPath::back() const {
  if (changes_.empty()) throw InvalidState("TimedPath::back: the path is empty");
  return changes_.back().cell;
}

Tick TimedPath::last_tick_of(std::size_t i) const {
  assert(i < changes_.size());
  return i + 1 < changes_.size() ? changes_[i + 1].tick - 1 : ticks_ - 1;
}

std::vector<Cell> TimedPath::to_dense() const {
  std::vector<Cell> out;
  out.reserve(size());
  for (std::size_t i = 0; i < changes_.size(); ++i)
    out.insert(out.end(), static_cast<std::size_t>(last_tick_of(i) - changes_[i].tick + 1), changes_[i].cell);
  return out;
}

}  // namespace mitl
