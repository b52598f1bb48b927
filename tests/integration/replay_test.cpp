// `mitl replay` end to end, in a real browser: simulate the paper's case study with `mitl sim`,
// write its page, open it in headless Chromium at a few ticks (`#t=N`) and read back the state
// the page mirrors into its DOM: robot cells against the trace's paths, term statuses against
// the monitor (pending before the tick it decides a term, decided from it on, the trace's
// verdict at the end), links against the core link predicate, the counters against the
// events. Bad input ends with exit 2 naming the file and the key.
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
#include <vector>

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

  fs::path trace() {
    const fs::path scenario = fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/paper_case_study.yaml";
    const Outcome sim = mitl("sim " + q(scenario) + " --out " + q(dir_ / "sim"));
    EXPECT_EQ(sim.code, 0) << sim.err;
    return dir_ / "sim" / "trace.json";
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

  fs::path dir_;
  int runs_ = 0;
};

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
  if (chromium().empty()) {
    const char* require = std::getenv("MITL_REQUIRE_CHROMIUM");
    if (require && std::string(require) == "1") FAIL() << "MITL_REQUIRE_CHROMIUM=1 but chromium is not installed";
    GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  }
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
  EXPECT_FALSE(fs::exists(out)) << "bad input writes nothing";

  const Outcome unwritable = mitl("replay " + q(tr) + " --out " + q(dir_ / "no_such_dir" / "page.html"));
  EXPECT_EQ(unwritable.code, 2);
  EXPECT_NE(unwritable.err.find("--out: cannot write"), std::string::npos) << unwritable.err;
  const Outcome directory = mitl("replay " + q(tr) + " --out " + q(dir_));
  EXPECT_EQ(directory.code, 2);
  EXPECT_NE(directory.err.find("is a directory"), std::string::npos) << directory.err;
}

}  // namespace
