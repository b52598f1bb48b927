// JSON forms of observations and decisions (journal_json.hpp). Field names follow message.hpp.
#include "journal_json.hpp"

#include <algorithm>
#include <charconv>
#include <limits>

namespace mitl::journal_detail {
namespace {

void cell_to(std::string& out, Cell c) {
  out += '[';
  append_int(out, c.row);
  out += ',';
  append_int(out, c.col);
  out += ']';
}

void message_to(std::string& out, const RadioMessage& m) {
  out += "{\"sender\":";
  append_json_string(out, m.sender);
  out += ",\"recipient\":";
  append_json_string(out, m.recipient);
  out += ",\"seq\":";
  append_int(out, m.seq);
  if (m.kind == MessageKind::Ack) {
    out += ",\"kind\":\"ack\",\"ack_seq\":";
    append_int(out, m.ack_seq);
    out += ",\"accepted\":[";
    for (std::size_t i = 0; i < m.accepted.size(); ++i) out += (i ? ",": "") + std::string(m.accepted[i] ? "true" : "false");
    out += "]}";
  } else {
    out += ",\"kind\":\"requests\",\"requests\":[";
    for (std::size_t i = 0; i < m.requests.size(); ++i) {
      const Request& r = m.requests[i];
      out += i ? ",{\"origin\":" : "{\"origin\":";
      append_json_string(out, r.origin);
      out += ",\"target\":";
      append_json_string(out, r.target);
      out += ",\"formula\":";
      append_json_string(out, r.formula);
      out += '}';
    }
    out += "]}";
  }
}

void report_to(std::string& out, const AgentReport& r) {
  out += "{\"kind\":";
  out += r.kind == AgentReport::Kind::Plan     ? "\"plan\""
         : r.kind == AgentReport::Kind::Replan ? "\"replan\""
         : r.kind == AgentReport::Kind::Task   ? "\"task\""
                                               : "\"no_solution\"";
  out += r.accepted ? ",\"accepted\":true,\"mission\":" : ",\"accepted\":false,\"mission\":";
  append_json_string(out, r.mission);
  out += ",\"requests\":[";
  for (std::size_t i = 0; i < r.requests.size(); ++i) {
    if (i) out += ',';
    append_json_string(out, r.requests[i]);
  }
  out += "],\"outcomes\":[";
  for (std::size_t i = 0; i < r.outcomes.size(); ++i) {
    const RequestOutcome& o = r.outcomes[i];
    out += i ? ",{\"accepted\":" : "{\"accepted\":";
    out += o.accepted ? "true" : "false";
    out += ",\"reason\":";
    append_int(out, static_cast<int>(o.reason));
    out += ",\"detail\":";
    append_json_string(out, o.detail);
    out += '}';
  }
  out += "]}";
}

/// Reads typed members; the first problem wins and later reads are no-ops.
class In {
 public:
  explicit In(std::string& problem) : problem_(problem) {}
  [[nodiscard]] bool ok() const { return problem_.empty(); }
  const Json* at(const Json& j, const char* name, const std::string& key) {
    if (!ok()) return nullptr;
    if (!j.is_object()) return bad(key, "is not an object");
    auto it = j.find(name);
    if (it == j.end()) return bad(key + "." + name, "is missing");
    return &*it;
  }
  std::int64_t integer(const Json& j, const char* name, const std::string& key, std::int64_t lo, std::int64_t hi) {
    const Json* v = at(j, name, key);
    if (v == nullptr) return 0;
    if (!v->is_number_integer()) return bad(key + "." + name, "is not an integer"), 0;
    const std::int64_t x = v->get<std::int64_t>();
    if (v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) return bad(key + "." + name, "is out of range"), 0;
    if (x < lo || x > hi) return bad(key + "." + name, "is out of range"), 0;
    return x;
  }
  std::string string(const Json& j, const char* name, const std::string& key) {
    const Json* v = at(j, name, key);
    if (v == nullptr) return {};
    if (!v->is_string()) return bad(key + "." + name, "is not a string"), std::string();
    return v->get<std::string>();
  }
  bool boolean(const Json& j, const char* name, const std::string& key) {
    const Json* v = at(j, name, key);
    if (v == nullptr) return false;
    if (!v->is_boolean()) return bad(key + "." + name, "is not a boolean"), false;
    return v->get<bool>();
  }
  const Json* array(const Json& j, const char* name, const std::string& key) {
    const Json* v = at(j, name, key);
    if (v != nullptr && !v->is_array()) return bad(key + "." + name, "is not an array");
    return v;
  }
  Cell cell(const Json& j, const char* name, const std::string& key) {
    const Json* v = at(j, name, key);
    if (v == nullptr) return {};
    if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number_integer() || !(*v)[1].is_number_integer())
      return bad(key + "." + name, "is not a [row, col] pair"), Cell{};
    const auto r = (*v)[0].get<std::int64_t>(), c = (*v)[1].get<std::int64_t>();
    constexpr std::int64_t kMax = std::int64_t{1} << 24;
    if (r < -kMax || r > kMax || c < -kMax || c > kMax) return bad(key + "." + name, "is out of range"), Cell{};
    return Cell{static_cast<int>(r), static_cast<int>(c)};
  }
  std::vector<std::string> strings(const Json& j, const char* name, const std::string& key) {
    std::vector<std::string> out;
    const Json* v = array(j, name, key);
    if (v == nullptr) return out;
    for (const Json& s : *v) {
      if (!s.is_string()) return bad(key + "." + name, "holds a non-string"), std::vector<std::string>{};
      out.push_back(s.get<std::string>());
    }
    return out;
  }
  std::vector<bool> booleans(const Json& j, const char* name, const std::string& key) {
    std::vector<bool> out;
    const Json* v = array(j, name, key);
    if (v == nullptr) return out;
    for (const Json& s : *v) {
      if (!s.is_boolean()) return bad(key + "." + name, "holds a non-boolean"), std::vector<bool>{};
      out.push_back(s.get<bool>());
    }
    return out;
  }
  const Json* bad(const std::string& key, const std::string& what) {
    if (ok()) problem_ = key + ": " + what;
    return nullptr;
  }

 private:
  std::string& problem_;
};

constexpr std::int64_t kU32 = std::numeric_limits<std::uint32_t>::max();
constexpr std::int64_t kMaxTick = std::int64_t{1} << 40;

std::optional<RadioMessage> message_from(const Json& j, const std::string& key, In& in) {
  RadioMessage m;
  m.sender = in.string(j, "sender", key);
  m.recipient = in.string(j, "recipient", key);
  m.seq = static_cast<std::uint32_t>(in.integer(j, "seq", key, 0, kU32));
  const std::string kind = in.string(j, "kind", key);
  if (!in.ok()) return std::nullopt;
  if (kind == "ack") {
    m.kind = MessageKind::Ack;
    m.ack_seq = static_cast<std::uint32_t>(in.integer(j, "ack_seq", key, 0, kU32));
    m.accepted = in.booleans(j, "accepted", key);
  } else if (kind == "requests") {
    m.kind = MessageKind::Requests;
    if (const Json* rs = in.array(j, "requests", key)) {
      for (std::size_t i = 0; i < rs->size() && in.ok(); ++i) {
        const std::string k = key + ".requests[" + std::to_string(i) + "]";
        m.requests.push_back(Request{in.string((*rs)[i], "origin", k), in.string((*rs)[i], "target", k),
                                     in.string((*rs)[i], "formula", k)});
      }
    }
  } else {
    in.bad(key + ".kind", "is neither \"requests\" nor \"ack\"");
  }
  if (!in.ok()) return std::nullopt;
  return m;
}

std::vector<RadioMessage> messages_from(const Json& j, const char* name, const std::string& key, In& in) {
  std::vector<RadioMessage> out;
  const Json* ms = in.array(j, name, key);
  if (ms == nullptr) return out;
  for (std::size_t i = 0; i < ms->size() && in.ok(); ++i)
    if (auto m = message_from((*ms)[i], key + "." + name + "[" + std::to_string(i) + "]", in)) out.push_back(std::move(*m));
  return out;
}

}  // namespace

void append_int(std::string& out, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_json_string(std::string& out, std::string_view s) {
  // Plain ASCII without quotes, backslashes or controls (names, formulas) is copied as it is;
  // anything else goes through the JSON library's escaping.
  const bool plain = std::all_of(s.begin(), s.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return u >= 0x20 && u < 0x7F && ch != '"' && ch != '\\';
  });
  if (plain) {
    out += '"';
    out.append(s);
    out += '"';
  } else {
    out += Json(std::string(s)).dump(-1, ' ', false, Json::error_handler_t::replace);
  }
}

void append_observation_json(std::string& out, const Observation& o) {
  out += "{\"tick\":";
  append_int(out, o.tick);
  out += ",\"cell\":";
  cell_to(out, o.cell);
  out += ",\"linked\":[";
  for (std::size_t i = 0; i < o.linked.size(); ++i) {
    if (i) out += ',';
    append_json_string(out, o.linked[i]);
  }
  out += "],\"inbox\":[";
  for (std::size_t i = 0; i < o.inbox.size(); ++i) {
    if (i) out += ',';
    message_to(out, o.inbox[i]);
  }
  out += ']';
  if (!o.tasks.empty()) {  // live tasks (World::give_task); absent in every other journal
    out += ",\"tasks\":[";
    for (std::size_t i = 0; i < o.tasks.size(); ++i) {
      if (i) out += ',';
      append_json_string(out, o.tasks[i]);
    }
    out += ']';
  }
  out += '}';
}

void append_decision_json(std::string& out, const Decision& d) {
  out += "{\"tick\":";
  append_int(out, d.tick);
  out += ",\"next\":";
  cell_to(out, d.next);
  out += ",\"outbox\":[";
  for (std::size_t i = 0; i < d.outbox.size(); ++i) {
    if (i) out += ',';
    message_to(out, d.outbox[i]);
  }
  out += "],\"reports\":[";
  for (std::size_t i = 0; i < d.reports.size(); ++i) {
    if (i) out += ',';
    report_to(out, d.reports[i]);
  }
  out += "],\"quiet_until\":";
  append_int(out, d.quiet_until);
  out += ",\"moves\":[";
  for (std::size_t i = 0; i < d.moves.size(); ++i) {
    out += i ? ",[" : "[";
    append_int(out, d.moves[i].tick);
    out += ',';
    append_int(out, d.moves[i].next.row);
    out += ',';
    append_int(out, d.moves[i].next.col);
    out += ']';
  }
  out += "]}";
}

std::optional<Observation> observation_from(const Json& j, const std::string& key, std::string& problem) {
  In in(problem);
  Observation o;
  o.tick = in.integer(j, "tick", key, 0, kMaxTick);
  o.cell = in.cell(j, "cell", key);
  o.linked = in.strings(j, "linked", key);
  o.inbox = messages_from(j, "inbox", key, in);
  if (j.contains("tasks")) o.tasks = in.strings(j, "tasks", key);
  if (!in.ok()) return std::nullopt;
  return o;
}

std::optional<Decision> decision_from(const Json& j, const std::string& key, std::string& problem) {
  In in(problem);
  Decision d;
  d.tick = in.integer(j, "tick", key, 0, kMaxTick);
  d.next = in.cell(j, "next", key);
  d.outbox = messages_from(j, "outbox", key, in);
  if (const Json* rs = in.array(j, "reports", key)) {
    for (std::size_t i = 0; i < rs->size() && in.ok(); ++i) {
      const std::string k = key + ".reports[" + std::to_string(i) + "]";
      const Json& r = (*rs)[i];
      AgentReport a;
      const std::string kind = in.string(r, "kind", k);
      if (kind == "plan") a.kind = AgentReport::Kind::Plan;
      else if (kind == "replan") a.kind = AgentReport::Kind::Replan;
      else if (kind == "no_solution") a.kind = AgentReport::Kind::NoSolution;
      else if (kind == "task") a.kind = AgentReport::Kind::Task;
      else if (in.ok()) in.bad(k + ".kind", "is not plan, replan, no_solution or task");
      a.accepted = in.boolean(r, "accepted", k);
      a.mission = in.string(r, "mission", k);
      a.requests = in.strings(r, "requests", k);
      if (const Json* os = in.array(r, "outcomes", k)) {
        for (std::size_t n = 0; n < os->size() && in.ok(); ++n) {
          const std::string ko = k + ".outcomes[" + std::to_string(n) + "]";
          RequestOutcome o;
          o.accepted = in.boolean((*os)[n], "accepted", ko);
          o.reason = static_cast<RejectReason>(in.integer((*os)[n], "reason", ko, 0, 5));
          o.detail = in.string((*os)[n], "detail", ko);
          a.outcomes.push_back(std::move(o));
        }
      }
      d.reports.push_back(std::move(a));
    }
  }
  d.quiet_until = in.integer(j, "quiet_until", key, 0, kMaxTick);
  if (const Json* ms = in.array(j, "moves", key)) {
    for (std::size_t i = 0; i < ms->size() && in.ok(); ++i) {
      const Json& m = (*ms)[i];
      if (!m.is_array() || m.size() != 3 || !m[0].is_number_integer() || !m[1].is_number_integer() || !m[2].is_number_integer()) {
        in.bad(key + ".moves[" + std::to_string(i) + "]", "is not a [tick, row, col] triple");
        break;
      }
      d.moves.push_back(PromisedMove{m[0].get<Tick>(), Cell{m[1].get<int>(), m[2].get<int>()}});
    }
  }
  if (!in.ok()) return std::nullopt;
  return d;
}

}  // namespace mitl::journal_detail
