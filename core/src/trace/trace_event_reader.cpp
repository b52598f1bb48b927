// The "events" part of read_trace() (docs/trace.md, "Events"): each event's fields by its type,
// and a replan's outcomes. Which robots the names stand for, tick order and the pairing of
// replans with acks are check_trace()'s rules.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "trace_parse.hpp"

namespace mitl::trace_detail {
namespace {

constexpr std::int64_t kMaxSeq = std::numeric_limits<std::uint32_t>::max();

constexpr RejectReason kReasons[] = {RejectReason::None,     RejectReason::Past,     RejectReason::Conflict,
                                     RejectReason::Budget,   RejectReason::NotForMe, RejectReason::OutsideFragment};

std::optional<RejectReason> parse_reason(const std::string& name) {
  for (RejectReason r : kReasons)
    if (name == to_string(r)) return r;
  return std::nullopt;
}

/// "a plan event", "an ack event".
std::string event_name(EventKind kind) {
  const std::string name = to_string(kind);
  const bool vowel = name.find_first_of("aeiou") == 0;
  return (vowel ? "an " : "a ") + name + " event";
}

class EventReader {
 public:
  EventReader(const Json& e, std::string key, Fields& f) : e_(e), key_(std::move(key)), f_(f) {}

  /// Reads the event into ev; false when any field did not read.
  bool read(TraceEvent& ev, bool& tick_ok, bool& has_outcomes) {
    const std::size_t before = f_.count();
    if (!f_.object(&e_, key_)) return false;
    // Bounded like the paths, so that tick + 1 is safe everywhere; whether it is inside this
    // run is check_trace()'s rule.
    if (auto tick = f_.integer(Fields::member(e_, "tick"), key_ + ".tick", 0, kMaxTraceTicks)) {
      ev.tick = *tick;
      tick_ok = true;
    }
    const auto type = f_.string(Fields::member(e_, "type"), key_ + ".type");
    const std::optional<EventKind> kind = type ? parse_event_kind(*type) : std::nullopt;
    if (type && !kind) f_.problem(key_ + ".type", "unknown event type '" + *type + "'");
    if (!kind) return false;
    ev.type = *kind;
    std::vector<std::string> known = {"tick", "type"};
    const auto want = [&](const char* name) {
      known.emplace_back(name);
      return Fields::member(e_, name);
    };
    const auto text = [&](const char* name, std::string& into) {
      if (auto s = f_.string(want(name), join(key_, name))) into = std::move(*s);
    };
    const auto seq = [&](const char* name, std::uint32_t& into) {
      if (auto n = f_.integer(want(name), join(key_, name), 0, kMaxSeq)) into = static_cast<std::uint32_t>(*n);
    };
    const auto requests = [&]() -> bool {
      auto list = f_.strings(want("requests"), join(key_, "requests"));
      if (list) ev.requests = std::move(*list);
      return list.has_value();
    };
    switch (*kind) {
      case EventKind::Collect:
      case EventKind::Deliver:
      case EventKind::Relay:
      case EventKind::Ack:
      case EventKind::Lost:
      case EventKind::InvalidMessage:
        text("from", ev.from);
        text("to", ev.to);
        seq("seq", ev.seq);
        if (*kind == EventKind::Collect || *kind == EventKind::Deliver || *kind == EventKind::Relay) {
          requests();
        } else if (*kind == EventKind::Ack) {
          seq("ack_seq", ev.ack_seq);
          if (auto flags = f_.booleans(want("accepted"), join(key_, "accepted"))) ev.accepted = std::move(*flags);
        } else {
          text("reason", ev.reason);
        }
        break;
      case EventKind::Plan:
      case EventKind::Replan:
      case EventKind::Task:
      case EventKind::NoSolution: {
        text("robot", ev.robot);
        if (auto ok = f_.boolean(want("accepted"), join(key_, "accepted"))) ev.ok = *ok;
        text("mission", ev.mission);
        const bool requests_ok = requests();
        if (*kind == EventKind::Replan || *kind == EventKind::Task) {
          const Json* outcomes = want("outcomes");
          // A replan written before outcomes were recorded has none; that is not a problem.
          has_outcomes = outcomes != nullptr;
          if (outcomes) read_outcomes(*outcomes, requests_ok ? &ev.requests : nullptr, ev.outcomes);
        }
        break;
      }
      case EventKind::Drop:
      case EventKind::InvalidMove:
        text("robot", ev.robot);
        text("reason", ev.reason);
        break;
    }
    f_.unknown_keys(e_, key_, known, event_name(*kind));
    return f_.count() == before;
  }

 private:
  /// One object per outcome: "request" (the text of the request at its index, left out past
  /// the requests), "accepted", "reason" (a known name; required when rejected), "detail".
  void read_outcomes(const Json& v, const std::vector<std::string>* requests, std::vector<RequestOutcome>& out) {
    const std::string key = join(key_, "outcomes");
    const Json* list = f_.array(&v, key);
    if (!list) return;
    for (std::size_t q = 0; q < list->size(); ++q) {
      const Json& o = (*list)[q];
      const std::string at = index(key, q);
      if (!f_.object(&o, at)) continue;
      f_.unknown_keys(o, at, {"request", "accepted", "reason", "detail"}, "an outcome");
      RequestOutcome r;
      const Json* request = Fields::member(o, "request");
      if (request || (requests && q < requests->size())) {
        auto text = f_.string(request, at + ".request");
        if (text && requests && q < requests->size() && *text != (*requests)[q])
          f_.problem(at + ".request", "'" + *text + "' is not requests[" + std::to_string(q) + "] '" + (*requests)[q] + "'");
      }
      const auto accepted = f_.boolean(Fields::member(o, "accepted"), at + ".accepted");
      r.accepted = accepted.value_or(false);
      if (const Json* reason = Fields::member(o, "reason")) {
        const auto name = reason->is_string() ? parse_reason(reason->get<std::string>()) : std::nullopt;
        if (name) r.reason = *name;
        else
          f_.problem(at + ".reason", (reason->is_string() ? "'" + reason->get<std::string>() + "'" : describe(*reason)) +
                                         " is not one of accepted, past, conflict, budget, not-for-me, outside-fragment");
      } else if (accepted == false) {
        f_.problem(at + ".reason", "missing: a rejected outcome says why (past, conflict, budget, not-for-me or "
                                   "outside-fragment)");
      }
      if (const Json* detail = Fields::member(o, "detail"))
        if (auto text = f_.string(detail, at + ".detail")) r.detail = std::move(*text);
      out.push_back(std::move(r));
    }
  }

  const Json& e_;
  std::string key_;
  Fields& f_;
};

}  // namespace

void read_events(const Json& events, Fields& f, ParsedTrace& out) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    TraceEvent ev;
    bool tick_ok = false, has_outcomes = false;
    const bool ok = EventReader(events[i], index("events", i), f).read(ev, tick_ok, has_outcomes);
    if (ev.type == EventKind::Replan && !has_outcomes) out.replans_without_outcomes.insert(i);
    out.file.recording.events.push_back(std::move(ev));
    out.event_ok.push_back(ok);
    out.event_tick_ok.push_back(tick_ok);
  }
}

}  // namespace mitl::trace_detail
