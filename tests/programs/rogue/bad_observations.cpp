// Bad observations for "mitl/obs/<R>", read by agent R. Stamped with a future tick by default
// so that they get past the agent's staleness check and reach validation; each one is wrong for
// a reason validation must catch (see the invariant in bad_samples.hpp).
#include <array>

#include "bad_common.hpp"

namespace mitl::rogue {
namespace {
using namespace detail;
using mitl_wire::Observation;

/// Below this tick, tick 0 is not yet "in the past" for the agent.
constexpr std::uint32_t kPastFrom = 10;

/// Own robot, tick + 1000, run id (real when known), cell on the grid, running, nothing else.
Observation base(const Context& c) {
  Observation o;
  o.robot(c.robot);
  o.tick(c.tick + 1000);
  o.cell(on_grid(c));
  o.status(0);
  o.run_id(run_or_random(c));
  return o;
}

std::uint16_t other_or_stranger(const Context& c) { return c.other == c.robot ? kNotARobot : c.other; }

Observation with_robot(const Context& c, std::uint16_t robot) {
  Observation o = base(c);
  o.robot(robot);
  return o;
}

Observation with_cell(const Context& c, std::int32_t row, std::int32_t col) {
  Observation o = base(c);
  o.cell(cell(row, col));
  return o;
}

/// "The run ended" / "you were dropped" for tick 0 while the run is well past it, off the grid.
Observation past_end(const Context& c, std::uint8_t status) {
  Observation o = with_cell(c, -1, -1);
  if (c.tick >= kPastFrom) {
    o.status(status);
    o.tick(0);
  }
  return o;
}

Observation with_linked(const Context& c, std::vector<std::uint16_t> linked) {
  Observation o = base(c);
  o.linked() = std::move(linked);
  return o;
}

Observation with_inbox(const Context& c, const mitl_wire::WireRadio& r) {
  Observation o = base(c);
  o.inbox().push_back(r);
  return o;
}

mitl_wire::WireRadio to_me(const Context& c) { return radio(other_or_stranger(c), c.robot, kFormula); }

const std::array<Variant<Observation>, 23> kTable = {{
    {Category::ForeignId, [](const Context& c) { return with_robot(c, kNotARobot); }},
    {Category::ForeignId, [](const Context& c) { return with_robot(c, kMaxId); }},
    {Category::ForeignId, [](const Context& c) { return with_robot(c, stranger(c)); }},
    {Category::ForeignId, [](const Context& c) { return with_robot(c, other_or_stranger(c)); }},
    {Category::OffGrid, [](const Context& c) { return with_cell(c, -1, -1); }},
    {Category::OffGrid, [](const Context& c) { return with_cell(c, c.grid.rows, c.grid.cols); }},
    {Category::OffGrid, [](const Context& c) { return with_cell(c, INT32_MAX, INT32_MIN); }},
    {Category::BadTick,
     [](const Context& c) {
       Observation o = with_cell(c, -1, -1);
       o.tick(kMaxTick);
       return o;
     }},
    {Category::BadTick, [](const Context& c) { return past_end(c, 1); }},
    {Category::BadTick, [](const Context& c) { return past_end(c, 2); }},
    {Category::BadRun,
     [](const Context& c) {
       Observation o = base(c);
       o.tick(c.tick + 1);
       o.run_id(wrong_run(c));
       return o;
     }},
    {Category::BadEnum,
     [](const Context& c) {
       Observation o = base(c);
       o.status(3);
       return o;
     }},
    {Category::BadEnum,
     [](const Context& c) {
       Observation o = base(c);
       o.status(255);
       return o;
     }},
    {Category::ForeignId, [](const Context& c) { return with_linked(c, {kNotARobot}); }},
    {Category::ForeignId, [](const Context& c) { return with_linked(c, {c.robot}); }},
    {Category::ForeignId,
     [](const Context& c) { return with_linked(c, {other_or_stranger(c), other_or_stranger(c)}); }},
    {Category::ForeignId,
     [](const Context& c) { return with_inbox(c, radio(c.robot, other_or_stranger(c), kFormula)); }},
    {Category::ForeignId, [](const Context& c) { return with_inbox(c, radio(kNotARobot, c.robot, kFormula)); }},
    {Category::BadEnum,
     [](const Context& c) {
       auto r = to_me(c);
       r.kind(9);
       return with_inbox(c, r);
     }},
    {Category::Oversize,
     [](const Context& c) { return with_linked(c, std::vector<std::uint16_t>(protocol::kMaxLinked + 1, c.other)); }},
    {Category::Oversize,
     [](const Context& c) {
       Observation o = base(c);
       for (std::size_t i = 0; i <= protocol::kMaxMessages; ++i) o.inbox().push_back(to_me(c));
       return o;
     }},
    {Category::Oversize,
     [](const Context& c) {
       auto r = to_me(c);
       while (r.requests().size() <= protocol::kMaxRequests) r.requests().push_back(r.requests()[0]);
       return with_inbox(c, r);
     }},
    {Category::Oversize,
     [](const Context& c) {
       return with_inbox(c, radio(other_or_stranger(c), c.robot, std::string(protocol::kMaxFormulaBytes + 1, 'F')));
     }},
}};

}  // namespace

std::size_t observation_variants() { return kTable.size(); }
Category observation_category(std::size_t i) { return kTable.at(i).category; }

Bad<Observation> bad_observation(std::size_t i, const Context& c) {
  const auto& v = kTable.at(i);
  return finish(c, v.category, v.make(c));
}

Bad<Observation> huge_formula_observation(const Context& c, std::size_t bytes) {
  return finish(c, Category::HugeFormula,
                with_inbox(c, radio(other_or_stranger(c), c.robot, std::string(bytes, 'F'))));
}

Bad<Observation> nul_carrier_observation(const Context& c) {
  auto r = to_me(c);
  r.requests()[0].formula(kNulFormula);
  r.requests().push_back(r.requests()[0]);
  r.requests()[1].origin(kNotARobot);
  r.accepted().push_back(true);
  return finish(c, Category::BadString, with_inbox(c, r));
}

Bad<Observation> forged_world(const Context& c) {
  Observation o = base(c);
  o.tick(0);
  return {o, Category::ForgedWorld, c.run.has_value()};
}

}  // namespace mitl::rogue
