// Bad decisions for "mitl/dec/<R>", read by the world. Each one is wrong for a reason
// convert()/the bus must catch whatever the tick; see the invariant in bad_samples.hpp.
#include <array>

#include "bad_common.hpp"

namespace mitl::rogue {
namespace {
using namespace detail;
using mitl_wire::Decision;

/// Own robot, current tick, run id (real when known), next cell on the grid, nothing else.
Decision base(const Context& c) {
  Decision d;
  d.robot(c.robot);
  d.tick(c.tick);
  d.next(on_grid(c));
  d.run_id(run_or_random(c));
  return d;
}

Decision with_robot(const Context& c, std::uint16_t robot) {
  Decision d = base(c);
  d.robot(robot);
  return d;
}

Decision with_next(const Context& c, std::int32_t row, std::int32_t col) {
  Decision d = base(c);
  d.next(cell(row, col));
  return d;
}

Decision with_tick_off_grid(const Context& c, std::uint32_t tick) {
  Decision d = with_next(c, -1, -1);
  d.tick(tick);
  return d;
}

Decision with_radio(const Context& c, const mitl_wire::WireRadio& r) {
  Decision d = base(c);
  d.outbox().push_back(r);
  return d;
}

mitl_wire::WireRadio own_radio(const Context& c) { return radio(c.robot, c.other, kFormula); }

Decision with_report(const Context& c, std::uint8_t kind, std::string mission, std::size_t requests) {
  Decision d = base(c);
  mitl_wire::WireReport rep;
  rep.kind(kind);
  rep.accepted(true);
  rep.mission(std::move(mission));
  for (std::size_t i = 0; i < requests; ++i) rep.requests().push_back(kFormula);
  d.reports().push_back(rep);
  return d;
}

/// A replan of one request whose one outcome is rejected for `reason` (a wire byte) with
/// `detail`: wrong when the byte names no RejectReason or the detail is over its bound.
Decision with_outcome(const Context& c, std::uint8_t reason, std::string detail) {
  Decision d = with_report(c, 2, kFormula, 1);
  d.reports()[0].accepted(false);
  mitl_wire::WireOutcome o;
  o.accepted(false);
  o.reason(reason);
  o.detail(std::move(detail));
  d.reports()[0].outcomes().push_back(o);
  return d;
}

const std::array<Variant<Decision>, 27> kTable = {{
    {Category::ForeignId, [](const Context& c) { return with_robot(c, kNotARobot); }},
    {Category::ForeignId, [](const Context& c) { return with_robot(c, kMaxId); }},
    {Category::ForeignId, [](const Context& c) { return with_robot(c, stranger(c)); }},
    {Category::ForeignId, [](const Context& c) { return with_robot(c, c.other == c.robot ? kNotARobot : c.other); }},
    {Category::OffGrid, [](const Context& c) { return with_next(c, -1, 0); }},
    {Category::OffGrid, [](const Context& c) { return with_next(c, c.grid.rows, c.grid.cols); }},
    {Category::OffGrid, [](const Context& c) { return with_next(c, INT32_MIN, INT32_MAX); }},
    {Category::BadTick, [](const Context& c) { return with_tick_off_grid(c, 0); }},
    {Category::BadTick, [](const Context& c) { return with_tick_off_grid(c, kMaxTick); }},
    {Category::BadTick, [](const Context& c) { return with_tick_off_grid(c, c.tick + 1000); }},
    {Category::BadRun,
     [](const Context& c) {
       Decision d = base(c);
       d.run_id(wrong_run(c));
       return d;
     }},
    {Category::BadEnum,
     [](const Context& c) {
       auto r = own_radio(c);
       r.kind(0);
       return with_radio(c, r);
     }},
    {Category::BadEnum,
     [](const Context& c) {
       auto r = own_radio(c);
       r.kind(255);
       return with_radio(c, r);
     }},
    {Category::BadEnum, [](const Context& c) { return with_report(c, 0, "", 0); }},
    {Category::BadEnum, [](const Context& c) { return with_report(c, 77, "", 0); }},
    {Category::ForeignId,
     [](const Context& c) {
       // Speaks for another robot.
       return with_radio(c, radio(c.other == c.robot ? kNotARobot : c.other, c.robot, kFormula));
     }},
    {Category::ForeignId,
     [](const Context& c) {
       auto r = own_radio(c);
       r.recipient(kNotARobot);
       return with_radio(c, r);
     }},
    {Category::ForeignId,
     [](const Context& c) {
       auto r = own_radio(c);
       r.requests()[0].origin(kMaxId);
       return with_radio(c, r);
     }},
    {Category::Oversize,
     [](const Context& c) {
       Decision d = base(c);
       for (std::size_t i = 0; i <= protocol::kMaxMessages; ++i) d.outbox().push_back(own_radio(c));
       return d;
     }},
    {Category::Oversize,
     [](const Context& c) {
       auto r = own_radio(c);
       while (r.requests().size() <= protocol::kMaxRequests) r.requests().push_back(r.requests()[0]);
       return with_radio(c, r);
     }},
    {Category::Oversize,
     [](const Context& c) {
       auto r = own_radio(c);
       r.accepted().assign(protocol::kMaxAccepted + 1, true);
       return with_radio(c, r);
     }},
    {Category::Oversize,
     [](const Context& c) {
       Decision d = with_report(c, 1, "", 0);
       while (d.reports().size() <= protocol::kMaxReports) d.reports().push_back(d.reports()[0]);
       return d;
     }},
    {Category::Oversize,
     [](const Context& c) { return with_report(c, 1, std::string(protocol::kMaxMissionBytes + 1, 'G'), 0); }},
    {Category::Oversize,
     [](const Context& c) {
       return with_radio(c, radio(c.robot, c.other, std::string(protocol::kMaxFormulaBytes + 1, 'F')));
     }},
    {Category::Oversize, [](const Context& c) { return with_report(c, 2, "", protocol::kMaxRequests + 1); }},
    {Category::BadEnum, [](const Context& c) { return with_outcome(c, 200, "no such reason"); }},
    {Category::Oversize,
     [](const Context& c) { return with_outcome(c, 2, std::string(protocol::kMaxDetailBytes + 1, 'G')); }},
}};

}  // namespace

std::size_t decision_variants() { return kTable.size(); }
Category decision_category(std::size_t i) { return kTable.at(i).category; }

Bad<Decision> bad_decision(std::size_t i, const Context& c) {
  const auto& v = kTable.at(i);
  return finish(c, v.category, v.make(c));
}

Bad<Decision> huge_formula_decision(const Context& c, std::size_t bytes) {
  return finish(c, Category::HugeFormula, with_radio(c, radio(c.robot, c.other, std::string(bytes, 'F'))));
}

Bad<Decision> nul_carrier_decision(const Context& c) {
  auto r = radio(c.robot, c.other, kNulFormula);
  r.requests().push_back(r.requests()[0]);
  r.requests()[1].origin(kNotARobot);
  r.accepted().push_back(true);
  return finish(c, Category::BadString, with_radio(c, r));
}

}  // namespace mitl::rogue
