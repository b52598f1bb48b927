#include "mitl/model/wts.hpp"

#include "mitl/base/error.hpp"

namespace mitl {

Wts::Wts(int step_ticks) : step_ticks_(step_ticks) {
  if (step_ticks < 1) throw InvalidArgument("Wts: step_ticks must be >= 1");
}

Wts Wts::from_grid(const Grid& grid, int step_ticks, const std::vector<bool>* allowed) {
  if (allowed && allowed->size() != static_cast<std::size_t>(grid.size()))
    throw InvalidArgument("Wts::from_grid: allowed mask size does not match the grid");
  Wts w(step_ticks);
  auto ok = [&](Cell c) { return grid.is_free(c) && (!allowed || (*allowed)[static_cast<std::size_t>(grid.index(c))]); };
  for (int r = 0; r < grid.rows(); ++r)
    for (int c = 0; c < grid.cols(); ++c)
      if (ok({r, c})) w.add_state({r, c});
  for (StateId s = 0; s < w.size(); ++s)
    for (const Cell& n : grid.free_neighbors(w.label(s)))
      if (ok(n)) w.add_transition(s, *w.find(n), 1);
  return w;
}

StateId Wts::add_state(Cell label) {
  if (index_.count(label)) throw InvalidArgument("Wts::add_state: duplicate label " + to_string(label));
  const auto id = static_cast<StateId>(labels_.size());
  labels_.push_back(label);
  out_.emplace_back();
  index_.emplace(label, id);
  return id;
}

void Wts::add_transition(StateId from, StateId to, int steps) {
  if (from < 0 || to < 0 || from >= size() || to >= size()) throw InvalidArgument("Wts::add_transition: unknown state");
  if (steps < 1) throw InvalidArgument("Wts::add_transition: steps must be >= 1");
  out_[static_cast<std::size_t>(from)].push_back({to, steps});
}

std::optional<StateId> Wts::find(Cell c) const {
  auto it = index_.find(c);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

}  // namespace mitl
