#include "mitl/experiment/campaign.hpp"

#include "mitl/exchange/task_arrivals.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "mitl/experiment/hosts_file.hpp"
#include "model/yaml_reader.hpp"

namespace mitl {
namespace {

using detail::Field;
using detail::LoadFailure;
using detail::YamlSource;

constexpr int kMaxFlowNesting = 32;

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

class CampaignParser {
 public:
  explicit CampaignParser(const YamlSource& src) : src_(src) {}

  Campaign parse() {
    const YAML::Node doc = load_document();
    const Field root{doc, "", "", doc.Mark().line >= 0 ? doc.Mark() : YAML::Mark()};
    const std::vector<Field> top =
        detail::read_map(src_, root, {"name", "scenarios", "mode", "transport", "exchange", "agile_strategy", "lookahead", "faults",
                                      "seeds", "jobs", "timeout_s", "deadline_ms", "hosts", "arrivals",
                                      // mode planning (planning_study.hpp)
                                      "robots", "region_sizes", "instances", "seed", "central_deadline_s"});
    c_.file = src_.file();
    c_.name = c_.file.empty() ? "campaign" : stem_of(c_.file);
    // The mode decides what the other keys may say, so it is read first.
    const std::string mode = detail::read_choice(src_, require(top, "mode"), {"sim", "launch", "planning"});
    if (mode == "planning") return parse_planning(top);
    for (const char* key : {"robots", "region_sizes", "instances", "seed", "central_deadline_s"})
      if (const Field* f = detail::find_entry(top, key))
        src_.fail_key(*f, std::string(key) + " is for mode planning (the timing study) only");
    c_.mode = mode == "sim" ? RunMode::Sim : RunMode::Launch;
    if (const Field* f = detail::find_entry(top, "name")) {
      c_.name = detail::read_string(src_, *f);
      if (c_.name.empty() || c_.name.size() > 200) src_.fail(*f, "must be a name of 1 to 200 characters");
    }
    read_scenarios(require(top, "scenarios"));
    read_transports(detail::find_entry(top, "transport"));
    c_.exchanges = read_choices(detail::find_entry(top, "exchange"), {"paper", "eager", "direct"}, "");
    c_.agile_strategies = read_choices(detail::find_entry(top, "agile_strategy"), {"partition", "staggered"}, "");
    c_.lookaheads = read_choices(detail::find_entry(top, "lookahead"), {"on", "off"}, "on");
    if (const Field* f = detail::find_entry(top, "arrivals")) read_arrivals(*f);
    if (const Field* f = detail::find_entry(top, "faults")) read_faults(*f);
    const Field& seeds = require(top, "seeds");
    read_seeds(seeds);
    if (const Field* f = detail::find_entry(top, "jobs")) c_.jobs = static_cast<int>(detail::read_int(src_, *f, 1, 256));
    if (const Field* f = detail::find_entry(top, "timeout_s")) {
      c_.timeout_s = detail::read_number(src_, *f, 0, 1e6);
      if (c_.timeout_s <= 0) src_.fail(*f, "must be a positive number of seconds");
    }
    if (const Field* f = detail::find_entry(top, "deadline_ms")) {
      if (c_.mode != RunMode::Launch)
        src_.fail_key(*f, "deadline_ms is the world's per-tick deadline over DDS: only for mode launch (sim runs have none)");
      c_.deadline_ms = static_cast<int>(detail::read_int(src_, *f, 10, 600000));
    }
    if (const Field* f = detail::find_entry(top, "hosts")) {
      if (c_.mode != RunMode::Launch)
        src_.fail_key(*f, "hosts places the processes of `mitl launch` on hosts: only for mode launch (sim runs in one "
                          "process)");
      c_.hosts = detail::read_string(src_, *f);
      if (c_.hosts.empty()) src_.fail(*f, "must be the path of a hosts file");
      const auto [line, column] = src_.content_start(f->mark());
      c_.hosts_line = line;
      c_.hosts_column = column;
    }
    for (std::size_t a = 0; a < c_.faults.size(); ++a)
      if (fault_kind_info(c_.faults[a].kind).network && c_.hosts.empty())
        src_.fail_key(fault_entries_[a], std::string("a ") + std::string(fault_kind_info(c_.faults[a].kind).name) +
                                             " fault acts on a host's network: it needs `hosts:` (a hosts file, "
                                             "e.g. ../hosts/three_hosts.yaml)");
    check_size(seeds);
    return std::move(c_);
  }

 private:
  // `mode: planning`: generated instances instead of scenarios, no faults, no seeds list.
  Campaign parse_planning(const std::vector<Field>& top) {
    const Field& mode = require(top, "mode");
    c_.mode = RunMode::Sim;
    PlanningCampaign p;
    p.line = mode.mark().line + 1;
    for (const char* key :
         {"scenarios", "transport", "exchange", "agile_strategy", "lookahead", "faults", "seeds", "deadline_ms", "hosts",
          "arrivals"})
      if (const Field* f = detail::find_entry(top, key))
        src_.fail_key(*f, std::string(key) + " is for modes sim and launch: mode planning generates its instances "
                                             "(robots, region_sizes, instances, seed)");
    if (const Field* f = detail::find_entry(top, "name")) {
      c_.name = detail::read_string(src_, *f);
      if (c_.name.empty() || c_.name.size() > 200) src_.fail(*f, "must be a name of 1 to 200 characters");
    }
    std::vector<std::pair<std::string, int>> seen;
    for (const Field& item : items(require(top, "robots"))) {
      p.robots.push_back(static_cast<int>(detail::read_int(src_, item, 1, 64)));
      no_duplicate(seen, item, std::to_string(p.robots.back()));
    }
    seen.clear();
    for (const Field& item : items(require(top, "region_sizes"))) {
      p.region_sizes.push_back(read_region_size(item));
      no_duplicate(seen, item, p.region_sizes.back().text());
    }
    const Field& instances = require(top, "instances");
    p.instances = static_cast<int>(detail::read_int(src_, instances, 1, static_cast<long long>(kMaxCampaignRuns)));
    if (const Field* f = detail::find_entry(top, "seed"))
      p.seed = static_cast<std::uint64_t>(detail::read_int(src_, *f, 0, std::numeric_limits<long long>::max() / 2));
    if (const Field* f = detail::find_entry(top, "central_deadline_s"))
      p.central_deadline_s = detail::read_number(src_, *f, 0, 86400);
    if (const Field* f = detail::find_entry(top, "jobs")) c_.jobs = static_cast<int>(detail::read_int(src_, *f, 1, 256));
    c_.timeout_s = std::max(300.0, 2 * p.central_deadline_s + 60);
    if (const Field* f = detail::find_entry(top, "timeout_s")) {
      c_.timeout_s = detail::read_number(src_, *f, 0, 1e6);
      if (c_.timeout_s < p.central_deadline_s + 10)
        src_.fail(*f, "must be at least central_deadline_s + 10 = " +
                          number_text(p.central_deadline_s + 10) +
                          " s: a run waits for the centralized baseline, then writes its row");
    }
    const double runs =
        static_cast<double>(p.robots.size()) * static_cast<double>(p.region_sizes.size()) * p.instances;
    if (runs > static_cast<double>(kMaxCampaignRuns))
      src_.fail_key(instances, "the campaign expands to " + std::to_string(static_cast<long long>(runs)) +
                                   " runs, more than " + std::to_string(kMaxCampaignRuns));
    c_.planning = std::move(p);
    return std::move(c_);
  }

  // "RxC" (rows x columns) or "N" (N x N), each side 2..256.
  RegionSize read_region_size(const Field& item) {
    const std::string text = item.is_null() || !item.node.IsScalar() ? std::string() : item.node.Scalar();
    RegionSize r;
    const auto x = text.find('x');
    auto side = [&](std::string_view s, int& out) {
      if (s.empty() || s.size() > 4 || !std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
        return false;
      out = std::stoi(std::string(s));
      return out >= 2 && out <= 256;
    };
    const bool ok = x == std::string::npos ? side(text, r.rows) && side(text, r.cols)
                                           : side(std::string_view(text).substr(0, x), r.rows) &&
                                                 side(std::string_view(text).substr(x + 1), r.cols);
    if (!ok)
      src_.fail(item, "must be a region size ROWSxCOLS or SIDE with sides 2..256 (e.g. 3x2 or 5), got " +
                          (text.empty() ? std::string("nothing") : "'" + text + "'"));
    return r;
  }

  YAML::Node load_document() { return detail::load_single_document(src_, "campaign", kMaxFlowNesting); }

  const Field& require(const std::vector<Field>& top, std::string_view key) {
    if (const Field* f = detail::find_entry(top, key)) return *f;
    throw LoadFailure{src_.diagnostic_at(1, 0, std::string(key), "missing required key '" + std::string(key) +
                                                                    "' in the campaign")};
  }

  // A scalar, or a non-empty sequence of them, as fields ("key[i]" for list items).
  std::vector<Field> items(const Field& f) {
    if (f.is_null()) src_.fail(f, "must be a value or a list of values, got nothing");
    if (!f.node.IsSequence()) return {f};
    if (f.node.size() == 0) src_.fail(f, "must not be an empty list");
    std::vector<Field> out;
    const YAML::Node& seq = f.node;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const YAML::Node item = seq[i];
      const YAML::Mark m = item.Mark().line >= 0 ? item.Mark() : f.mark();
      out.push_back(Field{item, f.path + "[" + std::to_string(i) + "]", f.name, m});
    }
    return out;
  }

  // A repeated value would give two runs the same configuration (and the same run id).
  void no_duplicate(std::vector<std::pair<std::string, int>>& seen, const Field& item, const std::string& value) {
    for (const auto& [v, line] : seen)
      if (v == value) src_.fail(item, "duplicate value " + value + " (first given at line " + std::to_string(line) + ")");
    seen.emplace_back(value, item.mark().line + 1);
  }

  void read_scenarios(const Field& f) {
    std::vector<std::pair<std::string, int>> seen;
    for (const Field& item : items(f)) {
      const std::string path = detail::read_string(src_, item);
      if (path.empty()) src_.fail(item, "must be the path of a scenario file");
      CampaignScenario s;
      s.written = path;
      s.path = path;
      s.label = stem_of(path);
      if (s.label.empty()) src_.fail(item, "must be the path of a scenario file, got '" + path + "'");
      const auto [line, column] = src_.content_start(item.mark());
      s.line = line;
      s.column = column;
      // The label names the scenario in run ids and results, so it must tell them apart.
      no_duplicate(seen, item, "'" + s.label + "' (scenarios are named by their file's stem)");
      c_.scenarios.push_back(std::move(s));
    }
  }

  void read_transports(const Field* f) {
    if (c_.mode == RunMode::Sim) {
      if (f) src_.fail_key(*f, "transport is for mode launch only: sim runs in one process over the in-memory bus");
      c_.transports = {"in-memory"};
      return;
    }
    c_.transports = read_choices(f, {"fastdds", "cyclone", "mixed"}, "fastdds");
  }

  std::vector<std::string> read_choices(const Field* f, std::initializer_list<std::string_view> choices,
                                        const std::string& absent) {
    if (!f) return {absent};
    std::vector<std::string> out;
    std::vector<std::pair<std::string, int>> seen;
    for (const Field& item : items(*f)) {
      out.push_back(detail::read_choice(src_, item, choices));
      no_duplicate(seen, item, out.back());
    }
    return out;
  }

  // `arrivals`: rates of online tasks per time unit, 0 (none) to 100, written canonically.
  void read_arrivals(const Field& f) {
    const auto [line, column] = src_.content_start(f.mark());
    c_.arrivals_line = line;
    c_.arrivals_column = column;
    std::vector<std::pair<std::string, int>> seen;
    for (const Field& item : items(f)) {
      const double rate = detail::read_number(src_, item, 0, 100);
      // Fixed notation, trailing zeros cut: the text goes into ids and into poisson:RATE.
      std::string text = std::to_string(rate);
      text.erase(text.find_last_not_of('0') + 1);
      if (text.back() == '.') text.pop_back();
      if (rate > 0 && text == "0") src_.fail(item, "must be 0 or at least 0.000001 tasks per time unit");
      c_.arrivals.push_back(text);
      no_duplicate(seen, item, c_.arrivals.back());
    }
  }

  FaultSpec read_fault(const Field& item, FaultKind kind) {
    if (item.is_null() || !item.node.IsScalar())
      src_.fail(item, "must be a " + std::string(fault_kind_info(kind).name) + " fault " +
                          std::string(fault_kind_info(kind).grammar));
    auto f = parse_fault(kind, item.node.Scalar());
    if (!f) src_.fail(item, f.error());
    return std::move(f).value();
  }

  void read_faults(const Field& faults) {
    // read_map takes an initializer list: the names of fault_kinds(), spelled out.
    const std::vector<Field> entries =
        detail::read_map(src_, faults, {"loss", "kill", "stall", "delay", "partition", "netloss", "flap", "restart"});
    fault_entries_ = entries;
    for (const Field& e : entries) {
      const FaultKindInfo* kind = find_fault_kind(e.name);
      if (!kind) src_.fail_key(e, "unknown fault '" + e.name + "'");  // unreachable: read_map checked
      if (!mode_supports(c_.mode, kind->kind))
        src_.fail_key(e, "mode " + std::string(to_string(c_.mode)) + " cannot realise a " + e.name +
                             " fault: `mitl sim` supports only loss (with --seed, --exchange, --lookahead); use "
                             "mode: launch");
      FaultAxis axis;
      axis.kind = kind->kind;
      axis.line = e.key_mark.line + 1;
      std::vector<std::pair<std::string, int>> seen;
      for (const Field& item : items(e)) {
        FaultValue v;
        const auto [line, column] = src_.content_start(item.mark());
        v.line = line;
        v.column = column;
        if (!item.is_null() && item.node.IsSequence()) {
          // Several faults of this kind in one run; a run has one loss probability.
          if (kind->kind == FaultKind::Loss) src_.fail(item, "a run has one loss probability, got a list");
          for (const Field& one : items(item)) v.faults.push_back(read_fault(one, kind->kind));
        } else if (!item.is_null() && item.node.IsScalar() && item.node.Scalar() == "none" &&
                   kind->kind != FaultKind::Loss) {
          // No fault of this kind (loss: 0 says the same for loss).
        } else {
          v.faults.push_back(read_fault(item, kind->kind));
        }
        no_duplicate(seen, item, v.text());
        axis.values.push_back(std::move(v));
      }
      c_.faults.push_back(std::move(axis));
    }
  }

  void read_seeds(const Field& f) {
    if (!f.is_null() && f.node.IsScalar()) {
      const auto n = detail::read_int(src_, f, 1, static_cast<long long>(kMaxCampaignRuns));
      for (long long s = 1; s <= n; ++s) c_.seeds.push_back(static_cast<std::uint64_t>(s));
      return;
    }
    if (f.is_null() || !f.node.IsSequence())
      src_.fail(f, "must be a number of seeds N (seeds 1..N) or a list of seeds");
    std::vector<std::pair<std::string, int>> seen;
    for (const Field& item : items(f)) {
      const auto s = detail::read_int(src_, item, 0, std::numeric_limits<long long>::max());
      no_duplicate(seen, item, std::to_string(s));
      c_.seeds.push_back(static_cast<std::uint64_t>(s));
    }
  }

  void check_size(const Field& seeds) {
    double runs = static_cast<double>(c_.scenarios.size() * c_.transports.size() * c_.exchanges.size() *
                                      c_.agile_strategies.size() * c_.lookaheads.size() * c_.seeds.size() *
                                      std::max<std::size_t>(1, c_.arrivals.size()));
    for (const FaultAxis& a : c_.faults) runs *= static_cast<double>(a.values.size());
    if (runs > static_cast<double>(kMaxCampaignRuns))
      src_.fail_key(seeds, "the campaign expands to " + std::to_string(static_cast<long long>(runs)) +
                               " runs, more than " + std::to_string(kMaxCampaignRuns));
  }

  const YamlSource& src_;
  Campaign c_;
  std::vector<Field> fault_entries_;  ///< the `faults` entries, one per axis (for later messages)
};

Diagnostic file_problem(const std::string& path, std::string message) {
  Diagnostic d;
  d.file = path;
  d.message = std::move(message);
  return d;
}

}  // namespace

std::string RegionSize::text() const { return std::to_string(rows) + "x" + std::to_string(cols); }

std::string FaultValue::text() const {
  if (faults.empty()) return "none";
  std::string out;
  for (const FaultSpec& f : faults) out += (out.empty() ? "" : "+") + f.text;
  return out;
}

Result<Campaign> parse_campaign(std::string_view yaml_text, std::string_view file) {
  const YamlSource src(yaml_text, std::string(file));
  try {
    return CampaignParser(src).parse();
  } catch (const LoadFailure& f) {
    return Result<Campaign>::failure(f.diagnostic);
  } catch (const YAML::Exception& e) {
    return Result<Campaign>::failure(src.diagnostic(e.mark, "", std::string("cannot read YAML: ") + e.what()));
  }
}

Result<Campaign> load_campaign_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<Campaign>::failure(file_problem(path, std::string("cannot open campaign file: ") + std::strerror(errno)));
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return Result<Campaign>::failure(file_problem(path, "cannot read campaign file"));
  const std::string text = buf.str();
  auto parsed = parse_campaign(text, path);
  if (!parsed) return parsed;
  Campaign c = std::move(parsed).value();
  const YamlSource src(text, path);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  for (std::size_t i = 0; i < c.scenarios.size(); ++i) {
    CampaignScenario& s = c.scenarios[i];
    const std::filesystem::path p(s.written);
    s.path = (p.is_absolute() || dir.empty() ? p : dir / p).lexically_normal().string();
    const std::string key = c.scenarios.size() > 1 ? "scenarios[" + std::to_string(i) + "]" : "scenarios";
    auto sc = load_scenario_file(s.path);
    if (!sc) {
      const Diagnostic& e = sc.error();
      std::string why = e.message;
      if (e.line > 0) why = "line " + std::to_string(e.line) + (e.key.empty() ? "" : ", key '" + e.key + "'") + ": " + why;
      return Result<Campaign>::failure(src.diagnostic_at(s.line, s.column, key,
                                                         "scenario " + s.path + " does not load: " + why,
                                                         static_cast<int>(s.written.size())));
    }
    s.exchange = std::string(to_string(sc->exchange));
    s.agile_strategy = std::string(to_string(sc->agile_strategy));
    s.ticks_per_unit = sc->ticks_per_unit;
    for (const RobotSpec& r : sc->robots) {
      s.robots.push_back(r.name);
      if (r.kind == RobotKind::Heavy && !r.mission.empty()) s.mission_robots.push_back(r.name);
    }
    s.has_tasks = !sc->tasks.empty();
    // Arrivals are drawn for the scenario as a run will draw them: what cannot take them is
    // refused here, at the key, before anything runs.
    for (const std::string& rate : c.arrivals) {
      if (rate == "0") continue;
      if (auto drawn = arrival_tasks_yaml(sc.value(), std::stod(rate), 1); !drawn)
        return Result<Campaign>::failure(src.diagnostic_at(c.arrivals_line, c.arrivals_column, "arrivals",
                                                           "scenario " + s.written + " cannot take arrivals: " + drawn.error()));
    }
  }
  if (!c.hosts.empty()) {
    const std::filesystem::path p(c.hosts);
    c.hosts_path = (p.is_absolute() || dir.empty() ? p : dir / p).lexically_normal().string();
    std::optional<HostsFile> hosts;
    for (const CampaignScenario& s : c.scenarios) {
      auto sc = load_scenario_file(s.path);
      auto h = load_hosts_file(c.hosts_path, sc ? &sc.value() : nullptr);
      if (!h) {
        const Diagnostic& e = h.error();
        std::string why = e.message;
        if (e.line > 0) why = "line " + std::to_string(e.line) + (e.key.empty() ? "" : ", key '" + e.key + "'") + ": " + why;
        return Result<Campaign>::failure(src.diagnostic_at(c.hosts_line, c.hosts_column, "hosts",
                                                           "hosts file " + c.hosts_path + " does not fit scenario " +
                                                               s.written + ": " + why,
                                                           static_cast<int>(c.hosts.size())));
      }
      hosts = std::move(h).value();
    }
    for (const FaultAxis& a : c.faults)
      for (const FaultValue& v : a.values)
        for (const FaultSpec& f : v.faults)
          if (!f.host.empty() && hosts && !hosts->host(f.host))
            return Result<Campaign>::failure(src.diagnostic_at(
                v.line, v.column, "faults." + std::string(fault_kind_info(a.kind).name),
                "no host named '" + f.host + "' in hosts file " + c.hosts, static_cast<int>(f.host.size())));
  }
  for (const FaultAxis& a : c.faults)
    for (const FaultValue& v : a.values)
      for (const FaultSpec& f : v.faults) {
        if (f.robot.empty()) continue;
        // kill:world@T and restart:world@T:S name the world, not a robot (mitl launch refuses a
        // scenario with a robot called world for them).
        if ((f.kind == FaultKind::Kill || f.kind == FaultKind::Restart) && f.robot == kWorldProcess) continue;
        for (const CampaignScenario& s : c.scenarios)
          if (std::find(s.robots.begin(), s.robots.end(), f.robot) == s.robots.end())
            return Result<Campaign>::failure(src.diagnostic_at(
                v.line, v.column, "faults." + std::string(fault_kind_info(a.kind).name),
                "no robot named '" + f.robot + "' in scenario " + s.written, static_cast<int>(f.robot.size())));
      }
  return c;
}

}  // namespace mitl
