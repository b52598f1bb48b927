// Reading a run journal back (journal_reader.hpp).
#include "mitl/journal/journal_reader.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "../trace/trace_parse.hpp"
#include "journal_json.hpp"
#include "mitl/base/error.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/journal/mcap_reader.hpp"
#include "mitl/trace/trace_reader.hpp"

namespace mitl {
namespace {

using journal_detail::Json;

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  Result<Journal, Diagnostic> run() { return run(mcap::read_mcap_file(path_)); }
  Result<Journal, Diagnostic> run(std::string_view bytes) { return run(mcap::read_mcap(bytes, path_)); }

  Result<Journal, Diagnostic> run(Result<mcap::McapFile, Diagnostic> file) {
    if (!file) return Result<Journal, Diagnostic>::failure(file.error());
    const mcap::McapFile& f = file.value();
    const mcap::Channel* run = f.channel("/mitl/run");
    if (run == nullptr)
      return fail("", f.complete ? "no /mitl/run channel: not a mitl-coord journal"
                                 : "no /mitl/run message: the journal ends before the run started");
    const mcap::Channel* ticks = f.channel("/mitl/ticks");
    const mcap::Channel* rounds = f.channel("/mitl/round");
    const mcap::Channel* end = f.channel("/mitl/end");
    bool started = false, ended = false;
    for (std::size_t n = 0; n < f.messages.size(); ++n) {
      const mcap::Message& m = f.messages[n];
      const bool is_run = m.channel_id == run->id;
      const bool is_ticks = ticks != nullptr && m.channel_id == ticks->id;
      const bool is_round = rounds != nullptr && m.channel_id == rounds->id;
      const bool is_end = end != nullptr && m.channel_id == end->id;
      if (!is_run && !is_ticks && !is_round && !is_end) continue;  // the Foxglove channels
      const std::string where = f.channel(m.channel_id)->topic + " message " + std::to_string(m.sequence);
      Json j = Json::parse(m.data, nullptr, /*allow_exceptions=*/false);
      if (j.is_discarded() || !j.is_object()) return fail(where, "is not a JSON object");
      if (!started && !is_run) return fail(where, "comes before /mitl/run");
      if (ended) return fail(where, "comes after /mitl/end");
      std::string problem;
      if (is_run) {
        if (started) return fail(where, "a second /mitl/run");
        started = true;
        problem = read_run(j);
      } else if (is_ticks) {
        problem = read_ticks(j);
      } else if (is_round) {
        problem = read_round(j);
      } else {
        ended = true;
        problem = read_end(j);
      }
      if (!problem.empty()) return fail(where, problem);
    }
    if (!started) return fail("", "no /mitl/run message: the journal ends before the run started");
    // /mitl/end read: the run is all there, even if the file lost its summary after it.
    out_.complete = ended;
    for (auto& [name, p] : out_.recording.paths) p.extend(out_.ticks);
    try {
      if (out_.complete) {
        out_.recording.verdict = evaluate_missions(out_.scenario, out_.recording.paths);
        out_.run = end_run_;
      } else {
        out_.truncation = f.complete ? "closed without /mitl/end" : f.truncation;
        out_.recording.truncated = true;
        out_.recording.verdict = evaluate_missions_so_far(out_.scenario, out_.recording.paths);
        start_run_["journal"] = Json{{"truncated_at_tick", out_.ticks - 1}, {"stopped", out_.truncation}};
        out_.run.json = start_run_.dump();
      }
    } catch (const Error& e) {
      return fail("", std::string("the recorded run cannot be judged: ") + e.what());
    }
    return std::move(out_);
  }

 private:
  std::string read_run(const Json& j) {
    auto str = [&](const char* k) -> const std::string* {
      auto it = j.find(k);
      return it != j.end() && it->is_string() ? it->get_ptr<const std::string*>() : nullptr;
    };
    const std::string* format = str("format");
    if (format == nullptr || *format != kJournalFormat) return std::string("format: not \"") + kJournalFormat + "\"";
    for (const char* k : {"writer", "scenario_file", "scenario_yaml", "exchange", "agile_strategy"})
      if (str(k) == nullptr) return std::string(k) + ": missing or not a string";
    JournalHeader& h = out_.header;
    h.writer = *str("writer");
    h.scenario_file = *str("scenario_file");
    h.scenario_yaml = *str("scenario_yaml");
    const auto exchange = exchange_mode_from(*str("exchange"));
    const auto strategy = agile_strategy_from(*str("agile_strategy"));
    if (!exchange) return "exchange: not paper, eager or direct";
    if (!strategy) return "agile_strategy: not partition or staggered";
    h.exchange = *exchange;
    h.agile_strategy = *strategy;
    auto faults = j.find("faults");
    if (faults == j.end() || !faults->is_object()) return "faults: missing or not an object";
    auto loss = faults->find("loss");
    auto seed = faults->find("seed");
    auto delay = faults->find("delay");
    if (loss == faults->end() || !loss->is_number() || seed == faults->end() || !seed->is_number_unsigned() ||
        delay == faults->end() || !delay->is_object())
      return "faults: needs a number loss, an unsigned seed and an object delay";
    h.loss = loss->get<double>();
    h.seed = seed->get<std::uint64_t>();
    for (const auto& [r, t] : delay->items()) {
      if (!t.is_number_integer() || t.get<std::int64_t>() < 0 || t.get<std::int64_t>() > 1000000) return "faults.delay." + r + ": not a tick count";
      h.delay[r] = t.get<int>();
    }
    auto lookahead = j.find("lookahead");
    if (lookahead == j.end() || !lookahead->is_boolean()) return "lookahead: missing or not a boolean";
    h.lookahead = lookahead->get<bool>();
    auto end_tick = j.find("end_tick");
    if (end_tick == j.end() || !end_tick->is_number_unsigned()) return "end_tick: missing or not a tick";
    h.end_tick = end_tick->get<Tick>();
    auto lockstep = j.find("lockstep_from");
    if (lockstep == j.end() || !lockstep->is_object()) return "lockstep_from: missing or not an object";
    for (const auto& [r, t] : lockstep->items()) {
      if (!t.is_number_unsigned()) return "lockstep_from." + r + ": not a tick";
      h.lockstep_from[r] = t.get<Tick>();
    }
    auto never = j.find("never_joined");
    if (never == j.end() || !never->is_array()) return "never_joined: missing or not an array";
    for (const Json& r : *never) {
      if (!r.is_string()) return "never_joined: not a list of robot names";
      h.never_joined.push_back(r.get<std::string>());
    }
    auto run = j.find("run");
    if (run == j.end() || !run->is_object()) return "run: missing or not an object";
    start_run_ = *run;
    h.run_json = run->dump();

    auto loaded = load_scenario(h.scenario_yaml, h.scenario_file);
    if (!loaded) return "scenario_yaml: the recorded scenario does not load: " + loaded.error().format();
    out_.scenario = std::move(loaded.value());
    if (auto tasks = j.find("tasks"); tasks != j.end()) {
      if (!tasks->is_array()) return "tasks: not an array";
      std::vector<TaskSpec> list;
      for (std::size_t i = 0; i < tasks->size(); ++i) {
        const Json& t = (*tasks)[i];
        auto at = t.find("at"), robot = t.find("robot"), mission = t.find("mission");
        if (!t.is_object() || at == t.end() || !at->is_number_unsigned() || robot == t.end() || !robot->is_string() ||
            mission == t.end() || !mission->is_string())
          return "tasks[" + std::to_string(i) + "]: needs a tick at, a string robot and a string mission";
        TaskSpec s;
        s.at = at->get<Tick>();
        s.robot = robot->get<std::string>();
        s.mission = mission->get<std::string>();
        list.push_back(std::move(s));
      }
      auto replaced = with_tasks(std::move(out_.scenario), std::move(list));
      if (!replaced) return replaced.error();
      out_.scenario = std::move(replaced.value());
      h.tasks = out_.scenario.tasks;
    }
    out_.scenario.exchange = h.exchange;
    out_.scenario.agile_strategy = h.agile_strategy;
    auto roster = j.find("roster");
    if (roster == j.end() || !roster->is_array() || roster->size() != out_.scenario.robots.size())
      return "roster: not the recorded scenario's robots";
    for (std::size_t i = 0; i < roster->size(); ++i)
      if (!(*roster)[i].is_string() || (*roster)[i].get<std::string>() != out_.scenario.robots[i].name)
        return "roster[" + std::to_string(i) + "]: not the recorded scenario's robot " + out_.scenario.robots[i].name;
    for (const auto& [r, t] : h.lockstep_from)
      if (!out_.scenario.robot(r)) return "lockstep_from: " + r + " is not a robot of the scenario";
    for (const std::string& r : h.never_joined)
      if (!out_.scenario.robot(r)) return "never_joined: " + r + " is not a robot of the scenario";
    for (const RobotSpec& r : out_.scenario.robots) {
      TimedPath& p = out_.recording.paths[r.name];
      p.push_back(r.start);
      path_of_.push_back(&p);
    }
    return "";
  }

  std::string read_ticks(const Json& j) {
    auto from = j.find("from");
    auto to = j.find("to");
    if (from == j.end() || to == j.end() || !from->is_number_unsigned() || !to->is_number_unsigned())
      return "from, to: missing or not ticks";
    const Tick a = from->get<Tick>(), b = to->get<Tick>();
    if (a != out_.ticks) return "from: " + std::to_string(a) + ", expected " + std::to_string(out_.ticks);
    if (b < a || b >= kMaxTick) return "to: " + std::to_string(b) + " is before from or too large";
    auto moves = j.find("moves");
    if (moves == j.end() || !moves->is_array()) return "moves: missing or not an array";
    Tick last = a;
    for (std::size_t n = 0; n < moves->size(); ++n) {
      const Json& mv = (*moves)[n];
      const std::string key = "moves[" + std::to_string(n) + "]";
      if (!mv.is_array() || mv.size() != 4) return key + ": not [tick, robot, row, col]";
      for (const Json& x : mv)
        if (!x.is_number_integer()) return key + ": not [tick, robot, row, col]";
      const Tick t = mv[0].get<Tick>();
      const std::int64_t i = mv[1].get<std::int64_t>();
      const std::int64_t row = mv[2].get<std::int64_t>(), col = mv[3].get<std::int64_t>();
      if (t < last || t > b) return key + ": tick " + std::to_string(t) + " out of order or outside " + std::to_string(a) + ".." + std::to_string(b);
      if (i < 0 || static_cast<std::size_t>(i) >= path_of_.size()) return key + ": robot index " + std::to_string(i) + " is not in the roster";
      if (!out_.scenario.grid.in_bounds(Cell{static_cast<int>(std::clamp<std::int64_t>(row, -1, 1 << 24)),
                                             static_cast<int>(std::clamp<std::int64_t>(col, -1, 1 << 24))}))
        return key + ": the cell is off the grid";
      TimedPath& p = *path_of_[static_cast<std::size_t>(i)];
      if (t < p.ticks()) return key + ": a second move of " + out_.scenario.robots[static_cast<std::size_t>(i)].name + " at tick " + std::to_string(t);
      p.append(t, Cell{static_cast<int>(row), static_cast<int>(col)});
      last = t;
    }
    auto events = j.find("events");
    if (events == j.end() || !events->is_array()) return "events: missing or not an array";
    trace_detail::ParsedTrace parsed;
    trace_detail::Fields fields(parsed.diagnostics);
    trace_detail::read_events(*events, fields, parsed);
    if (!parsed.diagnostics.empty()) return parsed.diagnostics.front().key + ": " + parsed.diagnostics.front().message;
    Tick previous = out_.recording.events.empty() ? 0 : out_.recording.events.back().tick;
    for (TraceEvent& e : parsed.file.recording.events) {
      if (e.tick < previous || e.tick > b) return "events: tick " + std::to_string(e.tick) + " out of order or after " + std::to_string(b);
      previous = e.tick;
      out_.recording.events.push_back(std::move(e));
    }
    // Live tasks, inserted as the world inserted them (World::give_task).
    if (auto given = j.find("given"); given != j.end()) {
      if (!given->is_array()) return "given: not an array";
      for (std::size_t n = 0; n < given->size(); ++n) {
        const Json& g = (*given)[n];
        const std::string key = "given[" + std::to_string(n) + "]";
        if (!g.is_array() || g.size() != 3 || !g[0].is_number_unsigned() || !g[1].is_number_unsigned() || !g[2].is_string())
          return key + ": not [tick, robot, mission]";
        const Tick at = g[0].get<Tick>();
        const auto i = g[1].get<std::size_t>();
        if (at + 1 < a || at > b) return key + ": tick " + std::to_string(at) + " outside " + std::to_string(a - 1) + ".." + std::to_string(b);
        if (i >= out_.scenario.robots.size() || out_.scenario.robots[i].kind != RobotKind::Heavy)
          return key + ": robot index " + std::to_string(i) + " is not a heavy robot of the roster";
        TaskSpec t;
        t.at = at;
        t.at_text = ticks_as_time(at, out_.scenario.ticks_per_unit);
        t.robot = out_.scenario.robots[i].name;
        t.mission = g[2].get<std::string>();
        t.index = out_.scenario.tasks.size();
        insert_task(out_.scenario.tasks, std::move(t));
        out_.given.push_back(GivenTask{at, i, g[2].get<std::string>()});
      }
    }
    out_.ticks = b + 1;
    return "";
  }

  std::string read_round(const Json& j) {
    JournalRound r;
    auto tick = j.find("tick");
    if (tick == j.end() || !tick->is_number_unsigned()) return "tick: missing or not a tick";
    r.tick = tick->get<Tick>();
    if (!out_.rounds.empty() && r.tick <= out_.rounds.back().tick) return "tick: rounds out of order";
    auto obs = j.find("observations");
    auto dec = j.find("decisions");
    if (obs == j.end() || !obs->is_object() || dec == j.end() || !dec->is_object()) return "observations, decisions: missing or not objects";
    std::string problem;
    for (const auto& [name, o] : obs->items()) {
      if (!out_.scenario.robot(name)) return "observations." + name + ": not a robot of the scenario";
      auto v = journal_detail::observation_from(o, "observations." + name, problem);
      if (!v) return problem;
      r.observations.emplace(name, std::move(*v));
    }
    for (const auto& [name, d] : dec->items()) {
      if (!r.observations.count(name)) return "decisions." + name + ": a decision without an observation";
      auto v = journal_detail::decision_from(d, "decisions." + name, problem);
      if (!v) return problem;
      r.decisions.emplace(name, std::move(*v));
    }
    out_.rounds.push_back(std::move(r));
    return "";
  }

  std::string read_end(const Json& j) {
    auto ticks = j.find("ticks");
    auto run = j.find("run");
    if (ticks == j.end() || !ticks->is_number_unsigned() || run == j.end() || !run->is_object()) return "ticks, run: missing or mistyped";
    const Tick t = ticks->get<Tick>();
    if (t != out_.ticks) return "ticks: " + std::to_string(t) + ", but the journal holds " + std::to_string(out_.ticks);
    end_run_.json = run->dump();
    return "";
  }

  Result<Journal, Diagnostic> fail(const std::string& where, const std::string& message) {
    Diagnostic d;
    d.file = path_;
    d.key = where;
    d.message = message;
    return Result<Journal, Diagnostic>::failure(d);
  }

  // A journal describes at most as many ticks as a trace may (the monitor walks them).
  static constexpr Tick kMaxTick = kMaxTraceTicks;
  std::string path_;
  Journal out_;
  std::vector<TimedPath*> path_of_;
  Json start_run_ = Json::object();
  RunInfo end_run_;
};

}  // namespace

namespace {

/// `read()`'s result, or a failure naming `file` if it throws: the reader checks what it
/// reads, and this is the net under a check it missed.
template <class Read>
Result<Journal, Diagnostic> guarded(const std::string& file, Read read) {
  try {
    return read();
  } catch (const std::exception& e) {
    Diagnostic d;
    d.file = file;
    d.message = std::string("unreadable journal: ") + e.what();
    return Result<Journal, Diagnostic>::failure(d);
  }
}

}  // namespace

Result<Journal, Diagnostic> read_journal_bytes(std::string_view bytes, const std::string& file_name) {
  return guarded(file_name, [&] { return Reader(file_name).run(bytes); });
}

Result<Journal, Diagnostic> read_journal(const std::string& path) {
  return guarded(path, [&] { return Reader(path).run(); });
}

Result<Journal, Diagnostic> journal_to_resume(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path current = fs::path(dir) / "run.mcap", previous = fs::path(dir) / "run.prev.mcap";
  std::error_code ec;
  std::optional<Journal> best;
  fs::path best_path;
  std::optional<Diagnostic> first_problem;
  for (const fs::path& p : {current, previous}) {
    if (!fs::exists(p, ec)) continue;
    auto j = read_journal(p.string());
    if (!j) {
      if (!first_problem) first_problem = j.error();
      continue;
    }
    if (!best || j.value().ticks > best->ticks) {
      best = std::move(j.value());
      best_path = p;
    }
  }
  if (!best) {
    if (first_problem) return Result<Journal, Diagnostic>::failure(*first_problem);
    Diagnostic d;
    d.file = current.string();
    d.message = "no journal to resume from (neither run.mcap nor run.prev.mcap in " + dir + ")";
    return Result<Journal, Diagnostic>::failure(d);
  }
  if (!best->complete && best_path != previous) {
    fs::rename(best_path, previous, ec);
    if (ec) {
      Diagnostic d;
      d.file = best_path.string();
      d.message = "cannot keep the journal as " + previous.string() + ": " + ec.message();
      return Result<Journal, Diagnostic>::failure(d);
    }
  }
  return std::move(*best);
}

std::string journal_trace(const Journal& journal) { return write_trace(journal.scenario, journal.recording, journal.run); }

}  // namespace mitl
