#include "trace_reader.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "command.hpp"

namespace mitl::cli {
namespace {

/// A replan's "outcomes"; exits 2 naming the key for a reason that is not one of the names of
/// to_string(RejectReason). Whether they fit the requests is check_trace()'s business.
std::vector<RequestOutcome> read_outcomes(const std::string& path, std::size_t event, const nlohmann::json& list) {
  std::vector<RequestOutcome> out;
  for (std::size_t q = 0; q < list.size(); ++q) {
    const auto& o = list.at(q);
    RequestOutcome r;
    r.accepted = o.at("accepted").get<bool>();
    r.detail = o.value("detail", "");
    const std::string reason = o.value("reason", to_string(RejectReason::None));
    bool known = false;
    for (RejectReason k : {RejectReason::None, RejectReason::Past, RejectReason::Conflict, RejectReason::Budget,
                           RejectReason::NotForMe, RejectReason::OutsideFragment})
      if (reason == to_string(k)) {
        r.reason = k;
        known = true;
      }
    if (!known)
      fail(path + ": key 'events[" + std::to_string(event) + "].outcomes[" + std::to_string(q) +
           "].reason': unknown reason '" + reason + "'");
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

Recording read_recording(const std::string& path) {
  std::ifstream f(path);
  if (!f) fail(path + ": cannot read the trace");
  Recording rec;
  try {
    const auto j = nlohmann::json::parse(f);
    if (j.value("format", "") != "mitl-trace/1") fail(path + ": key 'format': not a mitl-trace/1 file");
    for (const auto& [name, r] : j.at("robots").items())
      for (const auto& c : r.at("path")) rec.paths[name].push_back({c.at(0).get<int>(), c.at(1).get<int>()});
    for (const auto& e : j.at("events")) {
      TraceEvent ev;
      ev.tick = e.at("tick").get<Tick>();
      const std::string type = e.at("type").get<std::string>();
      const auto kind = parse_event_kind(type);
      if (!kind)
        fail(path + ": key 'events[" + std::to_string(rec.events.size()) + "].type': unknown event type '" + type + "'");
      ev.type = *kind;
      ev.from = e.value("from", "");
      ev.to = e.value("to", "");
      ev.robot = e.value("robot", "");
      ev.seq = e.value("seq", 0u);
      ev.requests = e.value("requests", std::vector<std::string>{});
      // plan/replan carry "accepted": bool, acks "accepted": [bool, ...].
      if (e.contains("accepted") && e.at("accepted").is_boolean()) ev.ok = e.at("accepted").get<bool>();
      else ev.accepted = e.value("accepted", std::vector<bool>{});
      ev.mission = e.value("mission", "");
      ev.reason = e.value("reason", "");
      // Replans carry one outcome per request (docs/trace.md); older traces have none.
      if (e.contains("outcomes")) ev.outcomes = read_outcomes(path, rec.events.size(), e.at("outcomes"));
      rec.events.push_back(std::move(ev));
    }
    for (const auto& [name, v] : j.at("verdict").items()) {
      RobotVerdict rv;
      rv.satisfied = v.at("satisfied").get<bool>();
      for (const auto& t : v.at("terms")) rv.terms.push_back({t.at("term").get<std::string>(), t.at("satisfied").get<bool>()});
      rec.verdict[name] = std::move(rv);
    }
  } catch (const nlohmann::json::exception& e) {
    fail(path + ": not a valid trace: " + e.what());
  }
  return rec;
}

}  // namespace mitl::cli
