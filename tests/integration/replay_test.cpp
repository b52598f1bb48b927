// `mitl replay` end to end, in a real browser: simulate the paper's case study with `mitl sim`,
// write its page, open it in headless Chromium at a few ticks (`#t=N`) and read back the state
// the page mirrors into its DOM: robot cells against the trace's paths, term statuses against
// the monitor (pending before the tick it decides a term, decided from it on, the trace's
// verdict at the end), links against the core link predicate, the counters against the
// events. Bad input ends with exit 2 naming the file and the key. The online case study
// (deploy/scenarios/case_study_online.yaml) checks the task panel: every task and request as
// the trace's "tasks" section and events record it, where each request is at a tick, seeking
// by clicking a task; a trace without tasks has no trace of the panel.
//
// Chromium runs in a process group of its own with HOME and --user-data-dir in the test's temp
// directory, under a timeout; the group and every process naming that directory (its crash
// handlers start sessions of their own) are killed on the way out, and the test checks that
// none is left. Without Chromium the browser tests are skipped, unless MITL_REQUIRE_CHROMIUM=1
// (deploy/test.sh sets it), which makes them fail.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>  // mkdtemp
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/formula/term_timeline.hpp"
#include "mitl/model/link.hpp"
#include "mitl/trace/trace_reader.hpp"
#include "support/process_watch.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using mitl::Tick;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

struct Outcome {
  int code = -1;
  std::string out, err;
};

/// The attributes of every start tag `<NAME ...>` in `html`, in document order.
std::vector<std::map<std::string, std::string>> tags(const std::string& html, const std::string& name) {
  std::vector<std::map<std::string, std::string>> out;
  const std::regex tag("<" + name + "(\\s[^>]*)?>");
  const std::regex attr("([a-zA-Z-]+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), tag); it != std::sregex_iterator(); ++it) {
    std::map<std::string, std::string> attrs;
    const std::string inside = (*it)[1].str();
    for (auto a = std::sregex_iterator(inside.begin(), inside.end(), attr); a != std::sregex_iterator(); ++a)
      attrs[(*a)[1].str()] = (*a)[2].str();
    out.push_back(std::move(attrs));
  }
  return out;
}

/// The text of `<output id="ID">`, or "<missing>".
std::string output(const std::string& html, const std::string& id) {
  std::smatch m;
  if (std::regex_search(html, m, std::regex("<output id=\"" + id + "\"[^>]*>([^<]*)</output>"))) return m[1].str();
  return "<missing>";
}

/// The part of `html` from the element with id `id` to its closing tag `</NAME>`.
std::string element(const std::string& html, const std::string& name, const std::string& id) {
  const auto at = html.find("<" + name + " id=\"" + id + "\"");
  if (at == std::string::npos) return {};
  const auto end = html.find("</" + name + ">", at);
  return html.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

/// Pids of the processes in process group `group` or whose command line names `marker`.
std::set<int> processes_of(pid_t group, const std::string& marker) {
  std::set<int> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const int pid = std::stoi(name);
    const std::string stat = mitl::testing::slurp(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 1));
    std::string state;
    int ppid = 0, pgrp = 0;
    if (!(fields >> state >> ppid >> pgrp) || state == "Z") continue;
    const std::string cmd = mitl::testing::slurp(e.path() / "cmdline");
    if (pgrp == group || cmd.find(marker) != std::string::npos) out.insert(pid);
  }
  return out;
}

/// Where Chromium is, or "" when it is not installed.
std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(p)) return p;
  return {};
}

/// Ends a browser test without Chromium: skipped, or failed under MITL_REQUIRE_CHROMIUM=1.
#define SKIP_WITHOUT_CHROMIUM()                                                                    \
  do {                                                                                             \
    if (chromium().empty()) {                                                                      \
      const char* require = std::getenv("MITL_REQUIRE_CHROMIUM");                                  \
      if (require && std::string(require) == "1") FAIL() << "MITL_REQUIRE_CHROMIUM=1 but chromium is not installed"; \
      GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";                     \
    }                                                                                              \
  } while (0)

/// `text` with the entities a serialized DOM writes in attributes and text undone.
std::string unescape(std::string text) {
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&nbsp;", " "}, {"&amp;", "&"}})
    for (auto at = text.find(entity); at != std::string::npos; at = text.find(entity, at + c.size()))
      text.replace(at, entity.size(), c);
  return text;
}

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "mitl_replay_test_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  Outcome mitl(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = q(MITL_CLI) + " " + args + " >" + q(out) + " 2>" + q(err);
    const int status = std::system(cmd.c_str());
    Outcome r;
    if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  /// The trace of `mitl sim SCENARIO` (the paper's case study by default), in DIR/OUT.
  fs::path trace(const fs::path& scenario = fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/paper_case_study.yaml",
                 const std::string& out = "sim") {
    const Outcome sim = mitl("sim " + q(scenario) + " --out " + q(dir_ / out));
    EXPECT_EQ(sim.code, 0) << sim.err;
    return dir_ / out / "trace.json";
  }

  /// The online case study's trace (four tasks, deploy/scenarios/case_study_online.yaml).
  fs::path online_trace() { return trace(fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/case_study_online.yaml", "online"); }

  /// The page of trace `tr`, written as DIR/NAME.
  fs::path page_of(const fs::path& tr, const std::string& name) {
    const fs::path page = dir_ / name;
    const Outcome r = mitl("replay " + q(tr) + " --out " + q(page));
    EXPECT_EQ(r.code, 0) << r.err;
    return page;
  }

  /// The DOM of `page` opened at `#t=tick`, serialized by headless Chromium after its scripts
  /// ran; "" (with a test failure) when the browser does not finish in time.
  std::string dom_at(const fs::path& page, Tick tick) {
    const std::string exe = chromium();
    const fs::path run = dir_ / ("chromium_" + std::to_string(runs_++));
    fs::create_directories(run / "home");
    const fs::path dom = run / "dom.html", err = run / "stderr.txt";
    // A shell only to send stdout and stderr to two files; it execs the browser, so the child
    // is Chromium itself, leader of its own process group.
    std::vector<std::string> argv = {
        "/bin/sh", "-c",
        "cd \"$1\" && export HOME=\"$1/home\" XDG_CONFIG_HOME=\"$1/home/.config\" XDG_CACHE_HOME=\"$1/home/.cache\" "
        "DBUS_SESSION_BUS_ADDRESS=disabled: && shift && exec \"$@\" >dom.html 2>stderr.txt",
        "sh", run.string(), exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
        "--disable-dev-shm-usage", "--user-data-dir=" + (run / "profile").string(), "--virtual-time-budget=1000",
        "--dump-dom", "file://" + fs::absolute(page).string() + "#t=" + std::to_string(tick)};
    std::optional<int> code;
    pid_t group = -1;
    {
      mitl::testing::Child child(argv);
      group = child.pid();
      code = child.wait(std::chrono::seconds(90));
      child.kill_group();
    }
    // Crash handlers leave the group (setsid) but name the profile directory.
    const std::string marker = run.string() + "/";
    std::set<int> left;
    for (int k = 0; k < 100; ++k) {
      left = processes_of(group, marker);
      for (const int pid : left) ::kill(pid, SIGKILL);
      if (left.empty()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_TRUE(left.empty()) << left.size() << " browser processes outlived the test";
    EXPECT_TRUE(code.has_value()) << "chromium did not finish within 90 s: " << slurp(err);
    EXPECT_EQ(code.value_or(-1), 0) << slurp(err);
    return slurp(dom);
  }

  /// What the page shows at each of `ticks` (distinct), from one browser run: opened at the
  /// first, a script after the page's own then seeks to every other through the page's own
  /// `#t=N` handling (hashchange) and copies the tick, the counters and the task panel as they
  /// are then into a snapshot. By tick; what it could not take is missing (a test failure).
  std::map<Tick, std::string> doms_at(const fs::path& page, const std::vector<Tick>& ticks) {
    std::string list;
    for (const Tick t : ticks) list += (list.empty() ? "" : ",") + std::to_string(t);
    const fs::path copy = with_script(page, "ticks_" + std::to_string(runs_) + ".html", "(function () {\n"
                     "  const ticks = [" + list + "];\n"
                     "  const box = document.createElement('div');\n"
                     "  document.body.appendChild(box);\n"
                     "  const part = (id) => { const e = document.getElementById(id); return e ? e.outerHTML : ''; };\n"
                     "  const snap = (t) => {\n"
                     "    const d = document.createElement('div');\n"
                     "    d.className = 'snapshot';\n"
                     "    d.dataset.tick = String(t);\n"
                     "    d.innerHTML = part('tick') + part('counters') + part('tasks-box') + part('relays') + part('map');\n"
                     "    box.appendChild(d);\n"
                     "  };\n"
                     "  let k = 0;\n"
                     "  const next = () => {\n"
                     "    snap(ticks[k]);\n"
                     "    if (++k === ticks.length) { document.documentElement.dataset.snapshots = 'done'; return; }\n"
                     "    window.addEventListener('hashchange', () => setTimeout(next, 0), { once: true });\n"
                     "    window.location.hash = '#t=' + ticks[k];\n"
                     "  };\n"
                     "  next();\n"
                     "}());");
    const std::string dom = dom_at(copy, ticks.front());
    EXPECT_NE(dom.find("data-snapshots=\"done\""), std::string::npos) << "the snapshots did not finish";
    std::map<Tick, std::string> out;
    const std::string mark = "<div class=\"snapshot\" data-tick=\"";
    for (auto at = dom.find(mark); at != std::string::npos;) {
      const auto next = dom.find(mark, at + 1);
      const Tick t = std::stoll(dom.substr(at + mark.size()));
      // Each snapshot as a page of its own for the helpers (data-ready is the page's).
      out[t] = "<html data-ready=\"true\">" + dom.substr(at, next == std::string::npos ? std::string::npos : next - at);
      at = next;
    }
    for (const Tick t : ticks) EXPECT_TRUE(out.count(t)) << "no snapshot of tick " << t;
    return out;
  }

  /// A copy of `page`, DIR/NAME, with `script` run after the page's own (last in its body).
  fs::path with_script(const fs::path& page, const std::string& name, const std::string& script) {
    std::string html = slurp(page);
    const auto end = html.rfind("</body>");
    EXPECT_NE(end, std::string::npos);
    html.insert(end == std::string::npos ? html.size() : end, "<script>" + script + "</script>\n");
    spit(dir_ / name, html);
    return dir_ / name;
  }

  fs::path dir_;
  int runs_ = 0;
};

/// `dom` without the text of its script elements (the page's own script names every id it makes).
std::string without_scripts(std::string dom) {
  for (auto at = dom.find("<script"); at != std::string::npos; at = dom.find("<script", at + 1)) {
    const auto end = dom.find("</script>", at);
    dom.erase(at, end == std::string::npos ? std::string::npos : end - at);
  }
  return dom;
}

/// The page's state at one tick, as the test expects it from the trace and core.
struct Expected {
  std::map<std::string, mitl::Cell> cells;
  std::map<std::string, std::vector<std::string>> statuses;  // robot -> per term
  std::set<std::pair<std::string, std::string>> links;
  int collected = 0, delivered = 0, dropped = 0;
};

Expected expected_at(const mitl::TraceFile& t, const std::map<std::string, std::vector<mitl::TermTimeline>>& timelines,
                     Tick tick) {
  Expected e;
  const mitl::Scenario& sc = t.scenario;
  std::map<std::string, Tick> drop;
  for (const mitl::TraceEvent& ev : t.recording.events)
    if (ev.type == mitl::EventKind::Drop) drop.emplace(ev.robot, ev.tick);
  for (const mitl::RobotSpec& r : sc.robots) e.cells[r.name] = t.recording.paths.at(r.name).at(tick);
  for (const auto& [robot, tls] : timelines)
    for (const mitl::TermTimeline& tl : tls) e.statuses[robot].push_back(mitl::to_string(tl.status_at(tick)));
  // The world's predicate on the positions of the tick; only live robots are linked.
  const auto live = [&](const std::string& r) { return !drop.count(r) || tick <= drop.at(r); };
  for (std::size_t i = 0; i < sc.robots.size(); ++i)
    for (std::size_t j = i + 1; j < sc.robots.size(); ++j) {
      const mitl::RobotSpec& a = sc.robots[i];
      const mitl::RobotSpec& b = sc.robots[j];
      if (live(a.name) && live(b.name) && mitl::linked(sc.grid, a, e.cells[a.name], b, e.cells[b.name], sc.metric))
        e.links.insert({a.name, b.name});
    }
  std::set<std::pair<std::string, std::uint32_t>> collected, delivered;
  for (const mitl::TraceEvent& ev : t.recording.events) {
    if (ev.tick > tick) break;
    if (ev.type == mitl::EventKind::Collect) collected.insert({ev.from, ev.seq});
    if (ev.type == mitl::EventKind::Deliver) delivered.insert({ev.from, ev.seq});
    if (ev.type == mitl::EventKind::Drop) ++e.dropped;
  }
  e.collected = static_cast<int>(collected.size());
  e.delivered = static_cast<int>(delivered.size());
  return e;
}

/// Compares the DOM Chromium gave for `tick` with `want`.
void expect_state(const std::string& dom, Tick tick, const Expected& want) {
  SCOPED_TRACE("tick " + std::to_string(tick));
  ASSERT_NE(dom.find("data-ready=\"true\""), std::string::npos) << "the page's script did not run:\n" << dom.substr(0, 2000);
  EXPECT_EQ(output(dom, "tick"), std::to_string(tick));
  EXPECT_EQ(output(dom, "collected"), std::to_string(want.collected));
  EXPECT_EQ(output(dom, "delivered"), std::to_string(want.delivered));
  EXPECT_EQ(output(dom, "dropped"), std::to_string(want.dropped));

  // <table id="state">: one row per robot, then one cell per term of that robot.
  const std::string table = element(dom, "table", "state");
  std::map<std::string, mitl::Cell> cells;
  std::map<std::string, std::vector<std::string>> statuses;
  const std::regex row("<tr\\s[^>]*data-robot=\"([^\"]+)\"[^>]*>(.*?)</tr>");
  for (auto it = std::sregex_iterator(table.begin(), table.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string tr = (*it)[0].str();
    const auto attrs = tags(tr, "tr").front();
    cells[attrs.at("data-robot")] = mitl::Cell{std::stoi(attrs.at("data-row")), std::stoi(attrs.at("data-col"))};
    for (const auto& td : tags(tr, "td")) statuses[attrs.at("data-robot")].push_back(td.at("data-term-status"));
  }
  EXPECT_EQ(cells, want.cells);
  std::map<std::string, std::vector<std::string>> want_statuses = want.statuses;
  for (auto it = statuses.begin(); it != statuses.end();) it = it->second.empty() ? statuses.erase(it) : std::next(it);
  EXPECT_EQ(statuses, want_statuses);

  std::set<std::pair<std::string, std::string>> links;
  for (const auto& li : tags(element(dom, "ul", "links"), "li")) links.insert({li.at("data-a"), li.at("data-b")});
  EXPECT_EQ(links, want.links);
}

TEST_F(ReplayTest, TheCaseStudyPlaysBackInABrowser) {
  SKIP_WITHOUT_CHROMIUM();
  const fs::path tr = trace();
  const fs::path page = dir_ / "page.html";
  const Outcome r = mitl("replay " + q(tr) + " --out " + q(page));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(page.string()), std::string::npos);
  const std::string html = slurp(page);
  const std::string text = slurp(tr);
  // Self-contained, and the size follows the trace (plus the page's own sources), not
  // robots x ticks.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_LT(html.size(), 2 * text.size() + 96 * 1024) << "page " << html.size() << " bytes, trace " << text.size();
  // Deterministic.
  ASSERT_EQ(mitl("replay " + q(tr) + " --out " + q(dir_ / "again.html")).code, 0);
  EXPECT_EQ(html, slurp(dir_ / "again.html"));

  auto read = mitl::read_trace(text);
  ASSERT_TRUE(read.ok());
  const mitl::TraceFile& t = read.value();
  const auto timelines = mitl::mission_timelines(t.scenario, t.recording.paths);
  const Tick last = t.recording.paths.begin()->second.ticks() - 1;

  // The ticks: the start, a first collect (a link), one tick before and at the first term
  // decided, a delivery, an F term's decision and the end of the run.
  std::set<Tick> ticks{0, last};
  for (const mitl::TraceEvent& e : t.recording.events)
    if (e.type == mitl::EventKind::Collect) {
      ticks.insert(e.tick);
      break;
    }
  for (const mitl::TraceEvent& e : t.recording.events)
    if (e.type == mitl::EventKind::Deliver) {
      ticks.insert(e.tick);
      break;
    }
  Tick first_decision = last;
  for (const auto& [robot, tls] : timelines)
    for (const mitl::TermTimeline& tl : tls)
      if (tl.decided_at > 0) first_decision = std::min(first_decision, tl.decided_at);
  ticks.insert(first_decision - 1);
  ticks.insert(first_decision);
  bool any_link = false;
  for (const Tick tick : ticks) {
    const Expected want = expected_at(t, timelines, tick);
    any_link = any_link || !want.links.empty();
    expect_state(dom_at(page, tick), tick, want);
  }
  EXPECT_TRUE(any_link) << "some checked tick should have a link (a collect is sent over one)";

  // At the end every term is decided and agrees with the verdict the trace recorded.
  const Expected end = expected_at(t, timelines, last);
  ASSERT_EQ(end.statuses.size(), t.recording.verdict.size());
  for (const auto& [robot, v] : t.recording.verdict) {
    ASSERT_EQ(end.statuses.at(robot).size(), v.terms.size()) << robot;
    for (std::size_t k = 0; k < v.terms.size(); ++k)
      EXPECT_EQ(end.statuses.at(robot)[k], v.terms[k].satisfied ? "satisfied" : "violated") << robot << " " << v.terms[k].term;
  }

  // A tick past the run opens at its last tick.
  expect_state(dom_at(page, 999999), last, end);

  // Text from the trace cannot end the data's <script> element or become markup.
  Json j = Json::parse(text);
  j["scenario"] = "</script><!--<script>x";
  spit(dir_ / "hostile.json", j.dump());
  ASSERT_EQ(mitl("replay " + q(dir_ / "hostile.json") + " --out " + q(dir_ / "hostile.html")).code, 0);
  EXPECT_EQ(slurp(dir_ / "hostile.html").find("</script><!--"), std::string::npos);
  const std::string hostile = dom_at(dir_ / "hostile.html", 5);
  EXPECT_NE(hostile.find("data-ready=\"true\""), std::string::npos);
  EXPECT_NE(hostile.find("Replay of &lt;/script&gt;&lt;!--&lt;script&gt;x"), std::string::npos);
}

// ---- the task panel (online tasks) ----

/// One task of the page's panel as the DOM gives it: its <li>'s attributes, its markup, and
/// the attributes of its requests' <li>s.
struct PanelTask {
  std::map<std::string, std::string> attrs;
  std::string html;
  std::vector<std::map<std::string, std::string>> requests;
};

/// The tasks of `<ol id="tasks">`, in page order.
std::vector<PanelTask> panel_tasks(const std::string& dom) {
  const std::string list = element(dom, "ol", "tasks");
  const std::string mark = "<li class=\"task";
  std::vector<PanelTask> out;
  for (auto at = list.find(mark); at != std::string::npos;) {
    const auto next = list.find(mark, at + 1);
    PanelTask t;
    t.html = list.substr(at, next == std::string::npos ? std::string::npos : next - at);
    const auto lis = tags(t.html, "li");
    t.attrs = lis.front();
    for (const auto& li : lis)
      if (li.count("class") && li.at("class") == "request") t.requests.push_back(li);
    out.push_back(std::move(t));
    at = next;
  }
  return out;
}

/// A tick in the trace's time units as the page writes it: "20", "22.18".
std::string units(Tick t, int tpu) {
  if (t % tpu == 0) return std::to_string(t / tpu);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", static_cast<double>(t) / tpu);
  return buf;
}

std::string tick_or_empty(const Json& v) { return v.is_null() ? "" : std::to_string(v.get<Tick>()); }

bool carries(const Json& event, const std::string& request) {
  for (const Json& r : event["requests"])
    if (r == request) return true;
  return false;
}

/// What the trace says of every task at any tick, from its "tasks" section and its events,
/// and of each task's formula from the monitor (core): the tick it is decided.
class TraceTasks {
 public:
  explicit TraceTasks(const std::string& text) : j_(Json::parse(text)) {
    auto read = mitl::read_trace(text);
    EXPECT_TRUE(read.ok());
    if (!read.ok()) return;
    const mitl::TraceFile& t = read.value();
    const mitl::Monitor monitor(t.recording.paths, t.scenario.ticks_per_unit);
    for (std::size_t i = 0; i < t.scenario.tasks.size(); ++i) {
      auto m = mitl::analyze_task(t.scenario, i);
      EXPECT_TRUE(m.ok()) << "task " << i;
      if (!m.ok()) return;
      Tick last = 0, failed = -1;
      for (const mitl::Formula& term : mitl::conjuncts(m.value().formula)) {
        const mitl::TermTimeline tl = mitl::term_timeline(monitor, term, t.scenario.ticks_per_unit);
        if (tl.satisfied) last = std::max(last, tl.decided_at);
        else failed = failed < 0 ? tl.decided_at : std::min(failed, tl.decided_at);
      }
      decided_.push_back(failed < 0 ? last : failed);
    }
  }
  const Json& json() const { return j_; }
  /// The run's last tick.
  Tick last() const { return j_["robots"].begin().value()["path"]["ticks"].get<Tick>() - 1; }
  const Json& tasks() const { return j_["tasks"]; }
  int tpu() const { return j_["ticks_per_unit"].get<int>(); }

  /// The task event of task k (its robot, at taken_at, its formula first), or null.
  Json task_event(std::size_t k) const {
    const Json& task = tasks()[k];
    for (const Json& e : j_["events"])
      if (e["type"] == "task" && e["robot"] == task["robot"] && e["tick"] == task["taken_at"] &&
          e["requests"][0] == task["mission"])
        return e;
    return nullptr;
  }
  /// "upcoming", "pending", then the monitor's verdict, which must be the trace's `holds`.
  std::string status(std::size_t k, Tick tick) const {
    const Json& task = tasks()[k];
    if (tick < task["at"].get<Tick>()) return "upcoming";
    if (tick < decided_.at(k)) return "pending";
    return task["holds"].get<bool>() ? "satisfied" : "violated";
  }
  /// The deliver event of request q of task k, or null.
  Json delivery(const Json& q) const {
    for (const Json& e : j_["events"])
      if (e["type"] == "deliver" && e["tick"] == q["delivered"] && carries(e, q["request"])) return e;
    return nullptr;
  }
  /// "accepted", "rejected" or "" (no answer): the recipient's first replan at or after the
  /// delivery that considered the request, and the reason of a rejection.
  std::pair<std::string, std::string> answer(const Json& q) const {
    const Json d = delivery(q);
    if (d.is_null()) return {"", ""};
    for (const Json& e : j_["events"]) {
      if (e["type"] != "replan" || e["robot"] != d["to"] || e["tick"].get<Tick>() < d["tick"].get<Tick>()) continue;
      for (const Json& o : e["outcomes"])
        if (o["request"] == q["request"])
          return o["accepted"].get<bool>() ? std::pair<std::string, std::string>{"accepted", ""}
                                           : std::pair<std::string, std::string>{"rejected", o["reason"].get<std::string>()};
    }
    return {"", ""};
  }
  /// Where request q of task k is at `tick`: state and the robot that has it.
  std::pair<std::string, std::string> where(std::size_t k, const Json& q, Tick tick) const {
    const Json& task = tasks()[k];
    if (task["taken_at"].is_null() || tick < task["taken_at"].get<Tick>()) return {"none", ""};
    if (q["collected"].is_null() || tick < q["collected"].get<Tick>()) return {"waiting", task["robot"]};
    if (q["delivered"].is_null() || tick < q["delivered"].get<Tick>()) {
      std::string holder;
      for (const Json& e : j_["events"]) {
        const Tick t = e["tick"].get<Tick>();
        if (t > tick) break;
        if (t >= q["collected"].get<Tick>() && (e["type"] == "collect" || e["type"] == "relay") && carries(e, q["request"]))
          holder = e["to"];
      }
      return {"carried", holder};
    }
    return {"delivered", delivery(q)["to"]};
  }

 private:
  Json j_;
  std::vector<Tick> decided_;
};

/// Compares the task panel Chromium gave for `tick` with what the trace says.
void expect_tasks(const std::string& dom, const TraceTasks& trace, Tick tick) {
  SCOPED_TRACE("tasks at tick " + std::to_string(tick));
  ASSERT_NE(dom.find("data-ready=\"true\""), std::string::npos) << "the page's script did not run:\n" << dom.substr(0, 2000);
  EXPECT_EQ(output(dom, "tick"), std::to_string(tick));
  const Json& tasks = trace.tasks();
  const std::vector<PanelTask> panel = panel_tasks(dom);
  ASSERT_EQ(panel.size(), tasks.size());
  int arrived = 0, en_route = 0;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    SCOPED_TRACE("task " + std::to_string(k));
    const Json& want = tasks[k];
    const std::map<std::string, std::string>& got = panel[k].attrs;
    const Tick at = want["at"].get<Tick>();
    arrived += at <= tick ? 1 : 0;
    EXPECT_EQ(got.at("data-at"), std::to_string(at));
    EXPECT_EQ(got.at("data-robot"), want["robot"].get<std::string>());
    EXPECT_EQ(got.at("data-taken-at"), tick_or_empty(want["taken_at"]));
    EXPECT_EQ(got.at("data-accepted"), want["accepted"].get<bool>() ? "true" : "false");
    EXPECT_EQ(got.at("data-holds"), want["holds"].get<bool>() ? "true" : "false");
    EXPECT_EQ(got.at("data-status"), trace.status(k, tick));
    if (tick <= at) {
      EXPECT_EQ(got.at("data-arriving"), tick == at ? "true" : "false");
    }
    // What a reader sees: the arrival in time units and ticks, the formula as written, the
    // own part's outcome with its reason.
    const std::string text = unescape(panel[k].html);
    EXPECT_NE(text.find("t=" + units(at, trace.tpu()) + " (tick " + std::to_string(at) + ")"), std::string::npos) << text;
    EXPECT_NE(text.find(want["mission"].get<std::string>()), std::string::npos) << text;
    const Json ev = trace.task_event(k);
    ASSERT_FALSE(ev.is_null()) << "the trace has no task event for task " << k;
    const Json& own = ev["outcomes"][0];
    const std::string reason = own["accepted"].get<bool>() ? "" : own["reason"].get<std::string>();
    EXPECT_EQ(got.at("data-reason"), reason);
    const std::string taken = want["taken_at"].is_null() ? "" : "tick " + std::to_string(want["taken_at"].get<Tick>());
    EXPECT_NE(text.find(want["accepted"].get<bool>() ? "own part taken at " + taken : "own part refused at " + taken + " (t="),
              std::string::npos)
        << text;
    if (!reason.empty()) {
      EXPECT_NE(text.find(": " + reason), std::string::npos) << text;
    }

    const Json& requests = want["requests"];
    ASSERT_EQ(panel[k].requests.size(), requests.size());
    for (std::size_t n = 0; n < requests.size(); ++n) {
      SCOPED_TRACE("request " + std::to_string(n));
      const Json& q = requests[n];
      const auto& r = panel[k].requests[n];
      EXPECT_EQ(unescape(r.at("data-request")), q["request"].get<std::string>());
      EXPECT_EQ(r.at("data-collected"), tick_or_empty(q["collected"]));
      EXPECT_EQ(r.at("data-delivered"), tick_or_empty(q["delivered"]));
      const std::string latency = q["delivered"].is_null() || want["taken_at"].is_null()
                                      ? ""
                                      : std::to_string(q["delivered"].get<Tick>() - want["taken_at"].get<Tick>());
      EXPECT_EQ(r.at("data-latency"), latency);
      if (!latency.empty()) {
        EXPECT_NE(text.find("latency " + latency + " ticks"), std::string::npos) << text;
      }
      for (const char* key : {"collected", "delivered"}) {
        if (!q[key].is_null()) {
          EXPECT_NE(text.find(std::string(key) + " at tick " + std::to_string(q[key].get<Tick>())), std::string::npos) << text;
        }
      }
      const auto [answer, why] = trace.answer(q);
      EXPECT_EQ(r.at("data-answer"), answer);
      EXPECT_EQ(r.at("data-reason"), why);
      const auto [state, holder] = trace.where(k, q, tick);
      EXPECT_EQ(r.at("data-state"), state);
      EXPECT_EQ(r.at("data-holder"), holder);
      en_route += state == "waiting" || state == "carried" ? 1 : 0;
    }
  }
  EXPECT_EQ(output(dom, "tasksarrived"), std::to_string(arrived));
  EXPECT_EQ(output(dom, "inflight"), std::to_string(en_route));
}

TEST_F(ReplayTest, TheTaskPanelShowsEveryTaskAsTheTraceRecordsIt) {
  SKIP_WITHOUT_CHROMIUM();
  const fs::path tr = online_trace();
  const TraceTasks trace(slurp(tr));
  const Json& tasks = trace.tasks();
  ASSERT_EQ(tasks.size(), 4u) << "deploy/scenarios/case_study_online.yaml gives four tasks";
  const fs::path page = page_of(tr, "online.html");
  const Tick last = trace.last();

  // The start (nothing arrived), every arrival (its request waits to be collected), the tick
  // before, at and after each collection and delivery (on the agile robot from the collection,
  // with its recipient from the delivery), the end (every task decided, every request
  // delivered and answered).
  std::set<Tick> ticks{0, last};
  bool carried = false;
  for (const Json& task : tasks) {
    ticks.insert(task["at"].get<Tick>());
    for (const Json& q : task["requests"]) {
      ASSERT_FALSE(q["collected"].is_null() || q["delivered"].is_null()) << "the case study delivers every request";
      const Tick c = q["collected"].get<Tick>(), d = q["delivered"].get<Tick>();
      carried = carried || c < d;
      for (const Tick t : {c - 1, c, c + 1, d - 1, d, d + 1}) ticks.insert(std::clamp<Tick>(t, 0, last));
    }
  }
  ASSERT_TRUE(carried) << "some request should spend a tick on the agile robot";
  // Each tick opened on its own (first and last), and all of them in one run, one after the
  // other as a user seeks (the panel is updated where it changed).
  expect_tasks(dom_at(page, *ticks.rbegin()), trace, *ticks.rbegin());
  const std::vector<Tick> in_order(ticks.begin(), ticks.end());
  const std::map<Tick, std::string> seen = doms_at(page, in_order);
  for (const Tick tick : ticks)
    if (seen.count(tick)) expect_tasks(seen.at(tick), trace, tick);
  const std::vector<Tick> backwards(ticks.rbegin(), ticks.rend());
  const std::map<Tick, std::string> back = doms_at(page, backwards);
  for (const Tick tick : ticks)
    if (back.count(tick)) expect_tasks(back.at(tick), trace, tick);
}

TEST_F(ReplayTest, ClickingATaskSeeksToItsArrival) {
  SKIP_WITHOUT_CHROMIUM();
  const fs::path tr = online_trace();
  const fs::path page = page_of(tr, "online.html");
  const TraceTasks trace(slurp(tr));
  const Json& tasks = trace.tasks();
  ASSERT_GE(tasks.size(), 3u);
  const Tick last = trace.last();
  // The page with a script after its own that clicks task k, as a user would, opened at `from`.
  const auto clicked = [&](std::size_t k, Tick from) {
    const std::string script = "document.querySelectorAll('#tasks li.task')[" + std::to_string(k) + "].click();";
    return dom_at(with_script(page, "clicked_" + std::to_string(k) + ".html", script), from);
  };
  for (const auto& [k, from] : std::vector<std::pair<std::size_t, Tick>>{{2, last}, {1, 0}}) {
    SCOPED_TRACE("click on task " + std::to_string(k) + " from tick " + std::to_string(from));
    const Tick at = tasks[k]["at"].get<Tick>();
    ASSERT_NE(at, from);
    const std::string dom = clicked(k, from);
    expect_tasks(dom, trace, at);
    const std::vector<PanelTask> panel = panel_tasks(dom);
    ASSERT_EQ(panel.size(), tasks.size());
    for (std::size_t n = 0; n < panel.size(); ++n)
      EXPECT_EQ(panel[n].attrs.at("class").find("selected") != std::string::npos, n == k) << panel[n].attrs.at("class");
  }
}

TEST_F(ReplayTest, RefusedTasksAndRejectedRequestsShowWhy) {
  SKIP_WITHOUT_CHROMIUM();
  // The online case study with two tasks more for R2: one that conflicts with its task at
  // t=30 (refused), one given to R1 that R2 cannot take (rejected at delivery).
  const std::string yaml = slurp(fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/case_study_online.yaml");
  ASSERT_NE(yaml.rfind("\ntasks:\n"), std::string::npos);
  spit(dir_ / "refusals.yaml", yaml + "  - {at: 35, robot: R2, mission: \"G[80,82] R2@W2.1\"}\n"
                                       "  - {at: 40, robot: R1, mission: \"F[80,82] R2@W2.2\"}\n");
  const fs::path tr = trace(dir_ / "refusals.yaml", "refusals");
  const TraceTasks trace(slurp(tr));
  bool refused = false, rejected = false;
  for (const Json& task : trace.tasks()) {
    refused = refused || !task["accepted"].get<bool>();
    for (const Json& q : task["requests"]) rejected = rejected || trace.answer(q).first == "rejected";
  }
  ASSERT_TRUE(refused && rejected) << "the scenario should have a refused task and a rejected request";
  const Tick last = trace.last();
  const std::string dom = dom_at(page_of(tr, "refusals.html"), last);
  expect_tasks(dom, trace, last);
  EXPECT_NE(dom.find("rejected: conflict"), std::string::npos);
}

TEST_F(ReplayTest, ATraceWithoutTasksHasNoTaskPanel) {
  SKIP_WITHOUT_CHROMIUM();
  const fs::path tr = trace();
  ASSERT_FALSE(Json::parse(slurp(tr)).contains("tasks"));
  const fs::path page = page_of(tr, "page.html");
  EXPECT_EQ(slurp(page).find("\"tasks\":"), std::string::npos) << "no task data in the page";
  const std::string dom = without_scripts(dom_at(page, 200));
  ASSERT_NE(dom.find("data-ready=\"true\""), std::string::npos);
  EXPECT_EQ(output(dom, "tick"), "200");
  for (const std::string absent : {"id=\"tasks-box\"", "id=\"tasks\"", "Online tasks", "task-legend", "id=\"tasksarrived\"",
                                   "id=\"inflight\"", "online task"})
    EXPECT_EQ(dom.find(absent), std::string::npos) << absent;
  // The same page with tasks has them all: the markers above are the panel's.
  const std::string with = without_scripts(dom_at(page_of(online_trace(), "online.html"), 0));
  for (const std::string present : {"id=\"tasks-box\"", "id=\"tasks\"", "Online tasks", "task-legend", "id=\"tasksarrived\"",
                                    "id=\"inflight\"", "online task"})
    EXPECT_NE(with.find(present), std::string::npos) << present;
}

/// The relay events of the trace `j` (JSON) as the page lists them: per tick, in trace order,
/// "FROM>TO#SEQ:REQUESTS".
std::map<Tick, std::vector<std::string>> trace_relays(const Json& j) {
  std::map<Tick, std::vector<std::string>> out;
  for (const Json& e : j["events"])
    if (e["type"] == "relay")
      out[e["tick"].get<Tick>()].push_back(e["from"].get<std::string>() + ">" + e["to"].get<std::string>() + "#" +
                                           std::to_string(e["seq"].get<long long>()) + ":" +
                                           std::to_string(e["requests"].size()));
  return out;
}

/// The attributes of the canvas `<canvas id="map">` in `dom`.
std::map<std::string, std::string> canvas_of(const std::string& dom) {
  for (auto& c : tags(dom, "canvas"))
    if (c["id"] == "map") return c;
  ADD_FAILURE() << "no canvas in the page";
  return {};
}

TEST_F(ReplayTest, RelaysBetweenAgileRobotsAreListedAndDrawnAtTheirTicks) {
  SKIP_WITHOUT_CHROMIUM();
  const fs::path tr = trace(fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/three_agile.yaml", "three");
  const Json j = Json::parse(slurp(tr));
  const std::map<Tick, std::vector<std::string>> relays = trace_relays(j);
  ASSERT_FALSE(relays.empty()) << "three_agile.yaml's agile robots relay at their meeting";
  auto read = mitl::read_trace(slurp(tr));
  ASSERT_TRUE(read.ok());
  const auto& paths = read.value().recording.paths;
  const Tick last = paths.begin()->second.ticks() - 1;
  // A relay whose two robots stand on the same cell (the meeting): drawn all the same.
  Tick same_cell = -1;
  for (const Json& e : j["events"])
    if (e["type"] == "relay" && same_cell < 0) {
      const Tick t = e["tick"].get<Tick>();
      if (paths.at(e["from"].get<std::string>()).at(t) == paths.at(e["to"].get<std::string>()).at(t)) same_cell = t;
    }
  ASSERT_GE(same_cell, 0) << "the partition strategy relays on one meeting cell";

  // Every relay tick, the tick before the first (nothing yet), a few after the last (fading,
  // then gone) and the end.
  std::set<Tick> ticks{0, last, relays.begin()->first - 1};
  for (const auto& [t, list] : relays) ticks.insert(t);
  for (Tick d = 1; d <= 5; ++d) ticks.insert(std::min(last, relays.rbegin()->first + d));
  const fs::path page = page_of(tr, "three.html");
  const std::map<Tick, std::string> seen = doms_at(page, std::vector<Tick>(ticks.begin(), ticks.end()));
  for (const Tick t : ticks) {
    SCOPED_TRACE("tick " + std::to_string(t));
    if (!seen.count(t)) continue;
    const std::string& dom = seen.at(t);
    EXPECT_EQ(output(dom, "tick"), std::to_string(t));
    std::vector<std::string> listed;
    for (const auto& li : tags(element(dom, "ul", "relays"), "li")) {
      EXPECT_EQ(li.at("data-tick"), std::to_string(t));
      listed.push_back(li.at("data-from") + ">" + li.at("data-to") + "#" + li.at("data-seq") + ":" + li.at("data-requests"));
    }
    EXPECT_EQ(listed, relays.count(t) ? relays.at(t) : std::vector<std::string>{});
    // Drawn: one arc per sender, receiver and tick over the last three ticks, t-2..t (a retry within a
    // tick draws none more).
    std::set<std::tuple<std::string, std::string, Tick>> arcs;
    for (const auto& [at, list] : relays)
      if (at <= t && at > t - 3)
        for (const std::string& r : list) arcs.insert({r.substr(0, r.find('>')), r.substr(r.find('>') + 1, r.find('#') - r.find('>') - 1), at});
    EXPECT_EQ(canvas_of(dom)["data-relays-drawn"], std::to_string(arcs.size()));
  }
  ASSERT_TRUE(seen.count(same_cell));
  EXPECT_NE(canvas_of(seen.at(same_cell))["data-relays-drawn"], "0") << "a relay on a shared cell is drawn";

  // The legend has the relay entry, and collect / deliver do not name one agile robot.
  const std::string dom = without_scripts(dom_at(page, same_cell));
  EXPECT_NE(dom.find("id=\"legend-relay\""), std::string::npos);
  EXPECT_NE(dom.find("relay (agile to agile)"), std::string::npos);
  EXPECT_NE(dom.find("collect (to an agile robot)"), std::string::npos);
  // A trace without relays (the paper's case study, one agile robot) has no relay entry.
  const std::string one = without_scripts(dom_at(page_of(trace(), "one.html"), 0));
  ASSERT_NE(one.find("data-ready=\"true\""), std::string::npos);
  EXPECT_EQ(one.find("legend-relay"), std::string::npos);
  EXPECT_NE(one.find("collect (to R0)"), std::string::npos);
}

TEST_F(ReplayTest, EachRobotHasTheColourRenderGivesIt) {
  SKIP_WITHOUT_CHROMIUM();
  const fs::path tr = trace(fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/three_agile.yaml", "three");
  const Json j = Json::parse(slurp(tr));
  // `mitl render`'s overview: one polyline per robot, its id the robot, its stroke the colour.
  const fs::path pictures = dir_ / "pictures";
  const Outcome r = mitl("render " + q(tr) + " --out " + q(pictures));
  ASSERT_EQ(r.code, 0) << r.err;
  std::map<std::string, std::string> render;
  for (const auto& p : tags(slurp(pictures / "overview.svg"), "polyline")) render[p.at("id")] = p.at("stroke");
  ASSERT_EQ(render.size(), j["robots"].size());
  std::set<std::string> distinct;
  for (const auto& [robot, c] : render) distinct.insert(c);
  EXPECT_EQ(distinct.size(), render.size()) << "one colour per robot";

  const std::string dom = dom_at(page_of(tr, "three.html"), 0);
  std::map<std::string, std::string> state, legend;
  for (const auto& tr_ : tags(element(dom, "table", "state"), "tr"))
    if (tr_.count("data-robot")) state[tr_.at("data-robot")] = tr_.at("data-colour");
  for (const auto& li : tags(element(dom, "ul", "legend"), "li"))
    if (li.count("data-robot")) legend[li.at("data-robot")] = li.at("data-colour");
  EXPECT_EQ(state, render) << "the page's robots (markers, trails, panel) in render's colours";
  EXPECT_EQ(legend, render) << "the legend's robots in render's colours";
}

TEST_F(ReplayTest, ASmallMapGetsACanvasThatFits) {
  SKIP_WITHOUT_CHROMIUM();
  // A 5x5 map (written here) and the 8x8 of two_robots_small.yaml: the cell size comes from the
  // room the page has, between 2 and 64 px; the map fills at least 80 % of that room's smaller
  // side unless cells of 64 px are reached, and never more than the room.
  spit(dir_ / "five.yaml", "name: five-by-five\nmap: |\n  .....\n  .#...\n  .....\n  ...#.\n  .....\n"
                           "regions:\n  A: {rows: [0, 4], cols: [0, 2]}\n  B: {rows: [0, 4], cols: [3, 4]}\n"
                           "robots:\n  R0: {kind: agile, start: [2, 2], sensing_radius: 1, hatch: 2}\n"
                           "  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1, mission: \"F[2,6] R1@A.5\"}\n"
                           "  R2: {kind: heavy, start: [4, 4], region: B, sensing_radius: 1, mission: \"G[4,6] R2@B.3\"}\n");
  for (const auto& [scenario, side] : std::vector<std::pair<fs::path, int>>{
           {dir_ / "five.yaml", 5}, {fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/two_robots_small.yaml", 8}}) {
    SCOPED_TRACE(scenario.string());
    const fs::path tr = trace(scenario, "small" + std::to_string(side));
    const std::string dom = dom_at(page_of(tr, "small" + std::to_string(side) + ".html"), 0);
    ASSERT_NE(dom.find("data-ready=\"true\""), std::string::npos);
    auto c = canvas_of(dom);
    const int cell = std::stoi(c["data-cell"]);
    const double room = std::min(std::stod(c["data-avail-width"]), std::stod(c["data-avail-height"]));
    EXPECT_GE(room, 320);
    EXPECT_LE(cell, 64);
    EXPECT_LE(cell * side, room);
    EXPECT_GE(cell * side, std::min(0.8 * room, 64.0 * side)) << "cell " << cell << " px, room " << room << " px";
    const std::string style = c["style"];
    EXPECT_NE(style.find("width: " + std::to_string(22 + side * cell + 2) + "px"), std::string::npos) << style;
  }
}

/// Expects exit 2 with stderr naming the file and containing `key`.
void expect_bad(const Outcome& r, const fs::path& file, const std::string& key) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(key), std::string::npos) << "expected '" << key << "' in: " << r.err;
}

TEST_F(ReplayTest, BadInputIsExitTwoNamingTheFileAndKey) {
  const fs::path out = dir_ / "page.html";
  const fs::path missing = dir_ / "does_not_exist.json";
  expect_bad(mitl("replay " + q(missing) + " --out " + q(out)), missing, "no such file");
  const fs::path garbage = dir_ / "garbage.json";
  spit(garbage, "this is {{ not JSON");
  expect_bad(mitl("replay " + q(garbage) + " --out " + q(out)), garbage, "not valid JSON");

  const fs::path tr = trace();
  const Json good = Json::parse(slurp(tr));
  const auto damaged = [&](const std::string& name, auto edit) {
    Json j = good;
    edit(j);
    spit(dir_ / name, j.dump());
    return dir_ / name;
  };
  const fs::path bad_cell = damaged("cell.json", [](Json& j) { j["robots"]["R1"]["path"]["changes"][3] = "north"; });
  expect_bad(mitl("replay " + q(bad_cell) + " --out " + q(out)), bad_cell, "robots.R1.path.changes[3]");
  const fs::path no_map = damaged("map.json", [](Json& j) { j.erase("map"); });
  expect_bad(mitl("replay " + q(no_map) + " --out " + q(out)), no_map, "map");
  const fs::path off_map =
      damaged("off.json", [](Json& j) { j["robots"]["R2"]["path"]["changes"][1] = Json::array({11, 99, 0}); });
  expect_bad(mitl("replay " + q(off_map) + " --out " + q(out)), off_map, "robots.R2.path");
  const fs::path bad_mission = damaged("mission.json", [](Json& j) { j["robots"]["R3"]["mission"] = "F[1,2] R3@"; });
  expect_bad(mitl("replay " + q(bad_mission) + " --out " + q(out)), bad_mission, "robots.R3.mission");
  Json online = Json::parse(slurp(online_trace()));
  online["tasks"][1]["mission"] = "F[1,2] R2@";
  spit(dir_ / "task.json", online.dump());
  expect_bad(mitl("replay " + q(dir_ / "task.json") + " --out " + q(out)), dir_ / "task.json", "tasks[1].mission");
  EXPECT_FALSE(fs::exists(out)) << "bad input writes nothing";

  const Outcome unwritable = mitl("replay " + q(tr) + " --out " + q(dir_ / "no_such_dir" / "page.html"));
  EXPECT_EQ(unwritable.code, 2);
  EXPECT_NE(unwritable.err.find("--out: cannot write"), std::string::npos) << unwritable.err;
  const Outcome directory = mitl("replay " + q(tr) + " --out " + q(dir_));
  EXPECT_EQ(directory.code, 2);
  EXPECT_NE(directory.err.find("is a directory"), std::string::npos) << directory.err;
}

}  // namespace
