// check_trace(): a trace checked on its own rules (docs/design.md §4), rebuilding the scenario from
// the trace alone. Every accessor reports what it cannot read instead of throwing, so a
// damaged trace yields a list of problems rather than the first exception.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "mitl/model/message.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/model/link.hpp"
#include "mitl/trace/trace.hpp"

namespace mitl {
namespace {

using Json = nlohmann::ordered_json;

/// A damaged trace could otherwise produce one problem per tick per robot.
constexpr std::size_t kMaxProblems = 1000;
/// Cell coordinates beyond this cannot come from a real grid and would overflow arithmetic.
constexpr std::int64_t kMaxCoord = 1 << 24;

std::optional<std::int64_t> as_int(const Json& v) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return std::nullopt;
    return static_cast<std::int64_t>(u);
  }
  if (v.is_number_integer()) return v.get<std::int64_t>();
  return std::nullopt;
}

std::optional<Cell> as_cell(const Json& v) {
  if (!v.is_array() || v.size() != 2) return std::nullopt;
  auto r = as_int(v[0]), c = as_int(v[1]);
  if (!r || !c || *r < -kMaxCoord || *r > kMaxCoord || *c < -kMaxCoord || *c > kMaxCoord) return std::nullopt;
  return Cell{static_cast<int>(*r), static_cast<int>(*c)};
}

const Json* member(const Json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

struct RobotTrace {
  RobotSpec spec;
  std::vector<Cell> path;
  bool ok = true;  ///< spec and path could be read
};

class Checker {
 public:
  explicit Checker(std::vector<std::string>& out) : out_(out) {}

  void run(const std::string& text) {
    Json j;
    try {
      j = Json::parse(text);
    } catch (const Json::exception& e) {
      problem(std::string("not valid JSON: ") + e.what());
      return;
    }
    if (!j.is_object()) {
      problem("the trace is not a JSON object");
      return;
    }
    read_header(j);
    read_robots(j);
    check_paths();
    check_events(j);
    check_verdict(j);
  }

 private:
  void problem(std::string msg) {
    if (out_.size() < kMaxProblems) {
      out_.push_back(std::move(msg));
    } else if (out_.size() == kMaxProblems) {
      out_.push_back("too many problems; the rest are not listed");
    }
  }
  void problem_at(Tick t, const std::string& robot, const std::string& msg) {
    problem("tick " + std::to_string(t) + ": robot " + robot + ": " + msg);
  }

  void read_header(const Json& j) {
    static const std::set<std::string> known = {"format",  "scenario", "ticks_per_unit", "map",
                                                "regions", "cells",    "sensing",        "exchange",
                                                "robots",  "events",   "verdict",        "run"};
    for (const auto& [key, value] : j.items())
      if (!known.count(key)) problem("unknown key '" + key + "'");
    const Json* fmt = member(j, "format");
    if (!fmt || !fmt->is_string()) {
      problem("format: missing, expected \"mitl-trace/1\"");
    } else if (fmt->get<std::string>() != "mitl-trace/1") {
      problem("format: '" + fmt->get<std::string>() + "' is not \"mitl-trace/1\"");
    }
    if (const Json* n = member(j, "scenario"); n && n->is_string()) {
      sc_.name = n->get<std::string>();
    } else {
      problem("scenario: missing or not a string");
    }
    const Json* k = member(j, "ticks_per_unit");
    auto kv = k ? as_int(*k) : std::nullopt;
    if (!kv || *kv < 1 || *kv > std::numeric_limits<int>::max()) {
      problem("ticks_per_unit: missing or not a positive integer");
      model_ok_ = false;
    } else {
      sc_.ticks_per_unit = static_cast<int>(*kv);
      sc_.ticks_per_unit_given = true;
    }
    read_map(j);
    read_regions(j);
    if (const Json* cells = member(j, "cells"); cells && cells->is_object()) {
      for (const auto& [name, v] : cells->items()) {
        auto c = as_cell(v);
        if (!c) {
          problem("cells." + name + ": expected [row, col]");
          model_ok_ = false;
        } else {
          sc_.cells[name] = *c;
        }
      }
    } else {
      problem("cells: missing or not an object");
    }
    const Json* metric = member(j, "sensing") ? member(*member(j, "sensing"), "metric") : nullptr;
    if (metric && *metric == "euclidean") {
      sc_.metric = SensingMetric::Euclidean;
    } else if (metric && *metric == "chebyshev") {
      sc_.metric = SensingMetric::Chebyshev;
    } else {
      problem("sensing.metric: missing or not \"euclidean\" / \"chebyshev\"");
      links_ok_ = false;
    }
    const Json* ex = member(j, "exchange");
    if (ex && *ex == "paper") {
      sc_.exchange = ExchangeMode::Paper;
    } else if (ex && *ex == "eager") {
      sc_.exchange = ExchangeMode::Eager;
    } else {
      problem("exchange: missing or not \"paper\" / \"eager\"");
    }
  }

  void read_map(const Json& j) {
    const Json* map = member(j, "map");
    std::string ascii;
    bool ok = map && map->is_array() && !map->empty();
    if (ok) {
      for (const Json& line : *map) {
        if (!line.is_string()) ok = false;
        if (ok) ascii += line.get<std::string>() + "\n";
      }
    }
    if (ok) {
      auto g = Grid::from_ascii(ascii);
      if (g) {
        sc_.grid = g.value();
        return;
      }
      problem("map: " + g.error().message);
    } else {
      problem("map: missing or not an array of strings");
    }
    grid_ok_ = false;
    model_ok_ = false;
  }

  void read_regions(const Json& j) {
    const Json* regions = member(j, "regions");
    if (!regions || !regions->is_object()) {
      problem("regions: missing or not an object");
      model_ok_ = false;
      return;
    }
    for (const auto& [name, v] : regions->items()) {
      const Json* rows = member(v, "rows");
      const Json* cols = member(v, "cols");
      auto rr = rows ? as_cell(*rows) : std::nullopt;  // a [lo, hi] pair reads like a cell
      auto cc = cols ? as_cell(*cols) : std::nullopt;
      if (!rr || !cc) {
        problem("regions." + name + ": expected {\"rows\": [lo, hi], \"cols\": [lo, hi]}");
        model_ok_ = false;
        continue;
      }
      sc_.regions.push_back(Region{name, rr->row, rr->col, cc->row, cc->col});
    }
  }

  void read_robots(const Json& j) {
    const Json* robots = member(j, "robots");
    if (!robots || !robots->is_object() || robots->empty()) {
      problem("robots: missing, empty or not an object");
      model_ok_ = false;
      return;
    }
    for (const auto& item : robots->items()) {
      const std::string name = item.key();  // a plain variable: clang 14 cannot capture bindings
      const Json& v = item.value();
      RobotTrace rt;
      rt.spec.name = name;
      auto bad = [&](const std::string& what) {
        problem("robot " + name + ": " + what);
        rt.ok = false;
      };
      const Json* kind = member(v, "kind");
      if (kind && *kind == "heavy") {
        rt.spec.kind = RobotKind::Heavy;
      } else if (kind && *kind == "agile") {
        rt.spec.kind = RobotKind::Agile;
      } else {
        bad("kind: missing or not \"heavy\" / \"agile\"");
      }
      const bool heavy = rt.spec.kind == RobotKind::Heavy;
      const Json* radius = member(v, "sensing_radius");
      if (radius && radius->is_number() && radius->get<double>() >= 0) {
        rt.spec.sensing_radius = radius->get<double>();
      } else {
        bad("sensing_radius: missing or not a number >= 0");
      }
      const Json* step = member(v, "step_ticks");
      auto sv = step ? as_int(*step) : std::nullopt;
      if (sv && *sv >= 1 && *sv <= std::numeric_limits<int>::max()) {
        rt.spec.step_ticks = static_cast<int>(*sv);
      } else {
        bad("step_ticks: missing or not a positive integer");
      }
      const Json* start = member(v, "start");
      if (auto c = start ? as_cell(*start) : std::nullopt) {
        rt.spec.start = *c;
      } else {
        bad("start: expected [row, col]");
      }
      if (heavy) {
        const Json* region = member(v, "region");
        const Json* mission = member(v, "mission");
        if (region && region->is_string()) rt.spec.region = region->get<std::string>();
        else bad("region: missing or not a string");
        if (mission && mission->is_string()) rt.spec.mission = mission->get<std::string>();
        else bad("mission: missing or not a string");
      } else {
        const Json* hatch = member(v, "hatch");
        const Json* flies = member(v, "flies");
        auto hv = hatch ? as_int(*hatch) : std::nullopt;
        if (hv && *hv >= 0 && *hv <= std::numeric_limits<int>::max()) rt.spec.hatch = static_cast<int>(*hv);
        else bad("hatch: missing or not an integer");
        if (flies && flies->is_boolean()) rt.spec.flies = flies->get<bool>();
        else bad("flies: missing or not a boolean");
      }
      const Json* path = member(v, "path");
      if (!path || !path->is_array() || path->empty()) {
        bad("path: missing, empty or not an array");
      } else {
        for (std::size_t k = 0; k < path->size(); ++k) {
          auto c = as_cell((*path)[k]);
          if (!c) {
            bad("path[" + std::to_string(k) + "]: expected [row, col]");
            break;
          }
          rt.path.push_back(*c);
        }
      }
      if (!rt.ok) model_ok_ = false;
      index_[name] = robots_.size();
      robots_.push_back(std::move(rt));
      sc_.robots.push_back(robots_.back().spec);
    }
  }

  [[nodiscard]] const RobotTrace* robot(const std::string& name) const {
    auto it = index_.find(name);
    return it == index_.end() ? nullptr : &robots_[it->second];
  }

  void check_paths() {
    for (const RobotTrace& r : robots_) {
      if (!r.ok) continue;
      if (len_ < 0) {
        len_ = static_cast<Tick>(r.path.size());
        len_robot_ = r.spec.name;
      }
      if (static_cast<Tick>(r.path.size()) != len_)
        problem("robot " + r.spec.name + ": path has " + std::to_string(r.path.size()) + " entries, " + len_robot_ +
                "'s has " + std::to_string(len_));
      if (r.path.front() != r.spec.start)
        problem_at(0, r.spec.name, "path starts on " + to_string(r.path.front()) + ", not on start " + to_string(r.spec.start));
      if (!grid_ok_) continue;
      const bool grounded = r.spec.kind == RobotKind::Heavy || !r.spec.flies;
      for (std::size_t k = 0; k < r.path.size(); ++k) {
        const Tick t = static_cast<Tick>(k);
        const Cell c = r.path[k];
        if (!sc_.grid.in_bounds(c)) {
          problem_at(t, r.spec.name, "on " + to_string(c) + ", outside the grid");
        } else if (grounded && !sc_.grid.is_free(c)) {
          problem_at(t, r.spec.name, "on " + to_string(c) + ", an obstacle");
        }
        if (k == 0 || c == r.path[k - 1]) continue;
        const std::string move = "moves " + to_string(r.path[k - 1]) + " -> " + to_string(c);
        if (manhattan(r.path[k - 1], c) != 1) {
          problem_at(t, r.spec.name, move + ", not to a 4-adjacent cell");
        } else if (t % r.spec.step_ticks != 0) {
          problem_at(t, r.spec.name, move + " off its step boundary (step_ticks " + std::to_string(r.spec.step_ticks) + ")");
        }
      }
    }
  }

  /// The robot named by event field `key`, reported when unknown.
  const RobotTrace* event_robot(const Json& e, const char* key, Tick t, const std::string& type) {
    const Json* v = member(e, key);
    if (!v || !v->is_string()) {
      problem("tick " + std::to_string(t) + ": " + type + " event without a '" + key + "' robot");
      return nullptr;
    }
    const RobotTrace* r = robot(v->get<std::string>());
    if (!r) problem("tick " + std::to_string(t) + ": " + type + " event names unknown robot '" + v->get<std::string>() + "'");
    return r;
  }

  bool positions_known(const RobotTrace& r, Tick t) const {
    return r.ok && grid_ok_ && t >= 0 && t < static_cast<Tick>(r.path.size());
  }

  void check_message(const Json& e, Tick t, EventKind kind) {
    const std::string type = to_string(kind);
    const RobotTrace* from = event_robot(e, "from", t, type);
    const RobotTrace* to = event_robot(e, "to", t, type);
    if (!member(e, "seq") || !as_int(*member(e, "seq"))) problem("tick " + std::to_string(t) + ": " + type + " event without a seq");
    if (kind == EventKind::Ack) {
      const Json* acc = member(e, "accepted");
      bool ok = acc && acc->is_array();
      if (ok)
        for (const Json& a : *acc) ok = ok && a.is_boolean();
      if (!ok) problem("tick " + std::to_string(t) + ": ack event without an 'accepted' list of booleans");
    } else {
      const Json* req = member(e, "requests");
      bool ok = req && req->is_array();
      if (ok)
        for (const Json& q : *req) ok = ok && q.is_string();
      if (!ok) problem("tick " + std::to_string(t) + ": " + type + " event without a 'requests' list of strings");
    }
    if (!from || !to) return;
    const std::string& fn = from->spec.name;
    if (from == to) problem_at(t, fn, type + " event to itself");
    if (kind == EventKind::Collect && to->spec.kind != RobotKind::Agile)
      problem_at(t, fn, "collect event to " + to->spec.name + ", which is not the agile robot");
    if (kind == EventKind::Deliver && to->spec.kind != RobotKind::Heavy)
      problem_at(t, fn, "deliver event to " + to->spec.name + ", which is not a heavy robot");
    for (const RobotTrace* r : {from, to}) {
      auto d = dropped_.find(r->spec.name);
      if (d != dropped_.end() && t > d->second)
        problem_at(t, r->spec.name, type + " event after it was dropped at tick " + std::to_string(d->second));
    }
    if (!links_ok_ || !positions_known(*from, t) || !positions_known(*to, t)) return;
    const Cell pf = from->path[static_cast<std::size_t>(t)], pt = to->path[static_cast<std::size_t>(t)];
    if (!linked(sc_.grid, from->spec, pf, to->spec, pt, sc_.metric))
      problem_at(t, fn, type + " event " + fn + " -> " + to->spec.name + " without a link (" + to_string(pf) + " and " +
                            to_string(pt) + ")");
  }

  void check_events(const Json& j) {
    const Json* events = member(j, "events");
    if (!events || !events->is_array()) {
      problem("events: missing or not an array");
      return;
    }
    Tick last = 0;
    for (std::size_t i = 0; i < events->size(); ++i) {
      const Json& e = (*events)[i];
      const std::string where = "events[" + std::to_string(i) + "]";
      const Json* tick = member(e, "tick");
      const Json* type = member(e, "type");
      auto tv = tick ? as_int(*tick) : std::nullopt;
      if (!tv || !type || !type->is_string()) {
        problem(where + ": expected an object with an integer 'tick' and a string 'type'");
        continue;
      }
      const Tick t = *tv;
      const std::string ty = type->get<std::string>();
      if (t < 0 || (len_ >= 0 && t >= len_)) problem(where + ": tick " + std::to_string(t) + " is outside the run");
      if (t < last) problem(where + ": tick " + std::to_string(t) + " comes after tick " + std::to_string(last));
      last = std::max(last, t);
      const std::optional<EventKind> kind = parse_event_kind(ty);
      if (!kind) {
        problem(where + ": unknown event type '" + ty + "'");
      } else if (*kind == EventKind::Collect || *kind == EventKind::Deliver || *kind == EventKind::Ack) {
        check_message(e, t, *kind);
        remember_message(e, t, *kind, i);
      } else if (*kind == EventKind::Lost || *kind == EventKind::InvalidMessage) {
        event_robot(e, "from", t, ty);
      } else if (const RobotTrace* r = event_robot(e, "robot", t, ty)) {
        check_robot_event(*r, e, t, *kind, i);
      }
    }
    check_replans_against_acks();
  }

  /// The deliver and ack events check_replans_against_acks() pairs replans with; events whose
  /// fields cannot be read were reported by check_message() and are left out.
  void remember_message(const Json& e, Tick t, EventKind kind, std::size_t index) {
    const Json* from = member(e, "from");
    const Json* to = member(e, "to");
    if (!from || !from->is_string() || !to || !to->is_string()) return;
    if (kind == EventKind::Deliver) {
      const Json* seq = member(e, "seq");
      auto requests = string_list(member(e, "requests"));
      auto sv = seq ? as_int(*seq) : std::nullopt;
      if (!sv || !requests) return;
      // Retries repeat (sender, seq) with the same requests; the first one stands for all.
      deliveries_.try_emplace({from->get<std::string>(), to->get<std::string>(), *sv}, Delivery{t, std::move(*requests)});
    } else if (kind == EventKind::Ack) {
      const Json* ack_seq = member(e, "ack_seq");
      const Json* acc = member(e, "accepted");
      auto av = ack_seq ? as_int(*ack_seq) : std::nullopt;
      if (!av || !acc || !acc->is_array()) return;
      AckSeen a{index, t, from->get<std::string>(), to->get<std::string>(), *av, {}};
      for (const Json& b : *acc) {
        if (!b.is_boolean()) return;
        a.accepted.push_back(b.get<bool>());
      }
      acks_.push_back(std::move(a));
    }
  }

  /// A replan is reported in the decision whose outbox carries the ack of that delivery, and
  /// the world stamps outbox messages with the tick they are sent at, one later than the
  /// decision's: the ack of a replan at tick t is an ack event from the robot at tick t + 1 whose
  /// ack_seq names a delivery to it (at or before t) of the same requests. A delivery answered
  /// again (a duplicate) repeats its first ack, so each delivery pairs once, with the first
  /// replan that matches; a replan whose ack was lost or not recorded is not cross-checked.
  void check_replans_against_acks() {
    // Indexed by (sender, tick) so that a long trace full of retried acks stays linear.
    std::map<std::pair<std::string, Tick>, std::vector<std::size_t>> by_sender;
    for (std::size_t k = 0; k < acks_.size(); ++k) by_sender[{acks_[k].from, acks_[k].tick}].push_back(k);
    std::set<std::tuple<std::string, std::string, std::int64_t>> paired;  // deliveries
    std::set<std::size_t> used;                                          // acks_ indices
    for (const ReplanSeen& rp : replans_) {
      if (rp.tick == std::numeric_limits<Tick>::max()) continue;  // reported as outside the run
      auto candidates = by_sender.find({rp.robot, rp.tick + 1});
      if (candidates == by_sender.end()) continue;
      for (std::size_t k : candidates->second) {
        const AckSeen& a = acks_[k];
        if (used.count(k)) continue;
        const std::tuple<std::string, std::string, std::int64_t> key{a.to, a.from, a.ack_seq};
        auto d = deliveries_.find(key);
        if (d == deliveries_.end() || d->second.tick > rp.tick || d->second.requests != rp.requests || paired.count(key))
          continue;
        used.insert(k);
        paired.insert(key);
        const std::string ack = "its ack (events[" + std::to_string(a.index) + "], " + a.from + " -> " + a.to +
                                " at tick " + std::to_string(a.tick) + ", ack_seq " + std::to_string(a.ack_seq) + ")";
        if (a.accepted.size() != rp.accepted.size()) {
          problem_at(rp.tick, rp.robot,
                     "replan (events[" + std::to_string(rp.index) + "]) has " + std::to_string(rp.accepted.size()) +
                         " outcome(s), " + ack + " " + std::to_string(a.accepted.size()) + " accepted flag(s)");
          break;
        }
        for (std::size_t q = 0; q < rp.accepted.size(); ++q)
          if (a.accepted[q] != rp.accepted[q])
            problem_at(rp.tick, rp.robot,
                       "replan (events[" + std::to_string(rp.index) + "]) outcomes[" + std::to_string(q) + "] '" +
                           rp.requests[q] + "' is " + (rp.accepted[q] ? "accepted" : "rejected") + ", " + ack + " says " +
                           (a.accepted[q] ? "accepted" : "rejected"));
        break;
      }
    }
  }

  /// The strings of a JSON array of strings; nullopt when `v` is absent or not one.
  static std::optional<std::vector<std::string>> string_list(const Json* v) {
    if (!v || !v->is_array()) return std::nullopt;
    std::vector<std::string> out;
    for (const Json& s : *v) {
      if (!s.is_string()) return std::nullopt;
      out.push_back(s.get<std::string>());
    }
    return out;
  }

  /// A replan's "outcomes" (docs/design.md §4, docs/trace.md): one object per entry of "requests",
  /// same order, {"request": text, "accepted": bool, "reason": name, "detail": text} with
  /// "reason" absent or "accepted" exactly when accepted; the event's "accepted" (switched to a
  /// new run) is true exactly when some outcome is. Traces written before outcomes were recorded
  /// have no "outcomes" and are not checked here. Consistent replans are kept for the ack check.
  void check_outcomes(const RobotTrace& r, const Json& e, Tick t, std::size_t index) {
    const std::string& name = r.spec.name;
    const std::string label = "replan (events[" + std::to_string(index) + "])";
    auto requests = string_list(member(e, "requests"));
    if (!requests) {
      problem_at(t, name, label + " without a 'requests' list of strings");
      return;
    }
    const Json* outcomes = member(e, "outcomes");
    if (!outcomes) return;
    if (!outcomes->is_array()) {
      problem_at(t, name, label + ": 'outcomes' is not an array");
      return;
    }
    if (outcomes->size() != requests->size()) {
      problem_at(t, name, label + " has " + std::to_string(outcomes->size()) + " outcome(s) for " +
                              std::to_string(requests->size()) + " request(s)");
      return;
    }
    static const std::set<std::string> keys = {"request", "accepted", "reason", "detail"};
    std::set<std::string> reasons;
    for (RejectReason k : {RejectReason::None, RejectReason::Past, RejectReason::Conflict, RejectReason::Budget,
                           RejectReason::NotForMe, RejectReason::OutsideFragment})
      reasons.insert(to_string(k));
    ReplanSeen seen{index, t, name, *requests, {}};
    bool readable = true;
    for (std::size_t q = 0; q < outcomes->size(); ++q) {
      const Json& o = (*outcomes)[q];
      const std::string at = label + " outcomes[" + std::to_string(q) + "]";
      if (!o.is_object()) {
        problem_at(t, name, at + ": expected an object");
        readable = false;
        continue;
      }
      for (const auto& [key, value] : o.items())
        if (!keys.count(key)) problem_at(t, name, at + ": unknown key '" + key + "'");
      const Json* text = member(o, "request");
      if (!text || !text->is_string()) {
        problem_at(t, name, at + ": no string 'request'");
      } else if (text->get<std::string>() != (*requests)[q]) {
        problem_at(t, name, at + ": request '" + text->get<std::string>() + "' is not requests[" + std::to_string(q) +
                                "] '" + (*requests)[q] + "'");
      }
      if (const Json* detail = member(o, "detail"); detail && !detail->is_string())
        problem_at(t, name, at + ": 'detail' is not a string");
      const Json* acc = member(o, "accepted");
      if (!acc || !acc->is_boolean()) {
        problem_at(t, name, at + ": no boolean 'accepted'");
        readable = false;
        continue;
      }
      const bool accepted = acc->get<bool>();
      seen.accepted.push_back(accepted);
      const Json* reason = member(o, "reason");
      if (reason && (!reason->is_string() || !reasons.count(reason->get<std::string>()))) {
        problem_at(t, name, at + ": reason " + reason->dump() +
                                " is not one of accepted, past, conflict, budget, not-for-me, outside-fragment");
        continue;
      }
      const bool says_accepted = !reason || reason->get<std::string>() == to_string(RejectReason::None);
      if (accepted && !says_accepted) {
        problem_at(t, name, at + ": accepted, but with reason '" + reason->get<std::string>() + "'");
      } else if (!accepted && !reason) {
        problem_at(t, name, at + ": rejected without a reason");
      } else if (!accepted && says_accepted) {
        problem_at(t, name, at + ": rejected, but with reason 'accepted'");
      }
    }
    if (!readable) return;
    const Json* acc = member(e, "accepted");
    if (acc && acc->is_boolean()) {
      const bool any = std::find(seen.accepted.begin(), seen.accepted.end(), true) != seen.accepted.end();
      if (acc->get<bool>() && !any)
        problem_at(t, name, label + " says accepted (switched to a new run), but no outcome is accepted");
      if (!acc->get<bool>() && any)
        problem_at(t, name, label + " says not accepted, but some outcome is accepted");
    }
    replans_.push_back(std::move(seen));
  }

  void check_robot_event(const RobotTrace& r, const Json& e, Tick t, EventKind kind, std::size_t index) {
    const std::string ty = to_string(kind);
    const std::string& name = r.spec.name;
    if (kind == EventKind::Drop) {
      if (dropped_.count(name)) {
        problem_at(t, name, "dropped twice");
        return;
      }
      dropped_[name] = t;
      if (!positions_known(r, t)) return;
      for (std::size_t k = static_cast<std::size_t>(t) + 1; k < r.path.size(); ++k) {
        if (r.path[k] != r.path[static_cast<std::size_t>(t)]) {
          problem_at(static_cast<Tick>(k), name, "moves after it was dropped at tick " + std::to_string(t));
          break;
        }
      }
    } else if (kind == EventKind::InvalidMove) {
      if (positions_known(r, t + 1) && r.path[static_cast<std::size_t>(t) + 1] != r.path[static_cast<std::size_t>(t)])
        problem_at(t + 1, name, "moves although its move at tick " + std::to_string(t) + " was refused");
    } else if (kind == EventKind::Plan || kind == EventKind::Replan || kind == EventKind::NoSolution) {
      const Json* acc = member(e, "accepted");
      if (!acc || !acc->is_boolean()) problem_at(t, name, ty + " event without a boolean 'accepted'");
      if (kind == EventKind::Replan) {
        check_outcomes(r, e, t, index);
      } else if (member(e, "outcomes")) {
        problem_at(t, name, ty + " event with 'outcomes' (only a replan has them)");
      }
    }
  }

  void check_verdict(const Json& j) {
    const Json* verdict = member(j, "verdict");
    if (!verdict || !verdict->is_object()) {
      problem("verdict: missing or not an object");
      return;
    }
    if (!model_ok_) {
      problem("verdict: not re-evaluated, the trace's map, regions, cells or robots could not be read");
      return;
    }
    // Missions that do not analyze are reported and left out of the re-evaluation.
    Scenario sc = sc_;
    for (RobotSpec& r : sc.robots) {
      if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
      auto m = analyze_mission(sc_, r.name, r.mission, /*from_scenario=*/false);
      if (!m) {
        problem("robot " + r.name + ": mission does not analyze: " + m.error().message);
        r.mission.clear();
      }
    }
    std::map<std::string, std::vector<Cell>> paths;
    for (const RobotTrace& r : robots_) paths[r.spec.name] = r.path;
    std::map<std::string, RobotVerdict> expected;
    try {
      expected = evaluate_missions(sc, paths);
    } catch (const Error& e) {
      problem(std::string("verdict: cannot be re-evaluated: ") + e.what());
      return;
    }
    const auto word = [](bool b) { return b ? std::string("satisfied") : std::string("violated"); };
    for (const auto& [name, v] : verdict->items())
      if (!expected.count(name)) problem("robot " + name + ": verdict recorded, but it has no mission");
    for (const auto& [name, want] : expected) {
      const Json* got = member(*verdict, name.c_str());
      const Json* sat = got ? member(*got, "satisfied") : nullptr;
      const Json* terms = got ? member(*got, "terms") : nullptr;
      if (!sat || !sat->is_boolean() || !terms || !terms->is_array()) {
        problem("robot " + name + ": verdict missing or malformed (the monitor says " + word(want.satisfied) + ")");
        continue;
      }
      if (sat->get<bool>() != want.satisfied)
        problem("robot " + name + ": verdict says " + word(sat->get<bool>()) + ", the monitor says " + word(want.satisfied));
      if (terms->size() != want.terms.size()) {
        problem("robot " + name + ": verdict has " + std::to_string(terms->size()) + " terms, the mission has " +
                std::to_string(want.terms.size()));
        continue;
      }
      for (std::size_t i = 0; i < want.terms.size(); ++i) {
        const Json& tj = (*terms)[i];
        const Json* text = member(tj, "term");
        const Json* ts = member(tj, "satisfied");
        const std::string label = "robot " + name + ": term " + std::to_string(i) + " '" + want.terms[i].term + "'";
        if (!text || *text != want.terms[i].term) problem(label + ": recorded with another text");
        if (!ts || !ts->is_boolean()) {
          problem(label + ": no boolean 'satisfied'");
        } else if (ts->get<bool>() != want.terms[i].satisfied) {
          problem(label + ": verdict says " + word(ts->get<bool>()) + ", the monitor says " + word(want.terms[i].satisfied));
        }
      }
    }
  }

  std::vector<std::string>& out_;
  Scenario sc_;
  std::vector<RobotTrace> robots_;
  std::map<std::string, std::size_t> index_;
  std::map<std::string, Tick> dropped_;
  /// A deliver event's tick and requests, keyed by (from, to, seq).
  struct Delivery {
    Tick tick = 0;
    std::vector<std::string> requests;
  };
  struct AckSeen {
    std::size_t index = 0;  ///< in "events"
    Tick tick = 0;
    std::string from, to;
    std::int64_t ack_seq = 0;
    std::vector<bool> accepted;
  };
  /// A replan whose outcomes were consistent on their own, for the ack cross-check.
  struct ReplanSeen {
    std::size_t index = 0;  ///< in "events"
    Tick tick = 0;
    std::string robot;
    std::vector<std::string> requests;
    std::vector<bool> accepted;  ///< per outcome
  };
  std::map<std::tuple<std::string, std::string, std::int64_t>, Delivery> deliveries_;
  std::vector<AckSeen> acks_;
  std::vector<ReplanSeen> replans_;
  Tick len_ = -1;  ///< common path length: that of the first readable path, len_robot_'s
  std::string len_robot_;
  bool grid_ok_ = true;
  bool links_ok_ = true;
  bool model_ok_ = true;
};

}  // namespace

TraceProblems check_trace(const std::string& trace_json) {
  TraceProblems out;
  Checker(out.problems).run(trace_json);
  return out;
}

}  // namespace mitl
