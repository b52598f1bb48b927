// The `mitl` command line as users run it: exit codes, JSON shapes, and bad input of every kind
// ending with exit code 2 and a message that points at the problem.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/soundness_scenario.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kCli = MITL_CLI;
const std::string kRoot = MITL_SOURCE_DIR;
const std::string kPaper = kRoot + "/deploy/scenarios/paper_case_study.yaml";

struct Outcome {
  int code = -1;
  std::string out, err;
};

Outcome mitl(const std::string& args) {
  const fs::path dir = fs::temp_directory_path();
  const std::string o = (dir / ("mitl_cli_out_" + std::to_string(::getpid()))).string();
  const std::string e = o + ".err";
  const int st = std::system((kCli + " " + args + " >" + o + " 2>" + e).c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  Outcome r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
  fs::remove(o);
  fs::remove(e);
  return r;
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

TEST(Cli, CheckPaperCaseStudy) {
  const Outcome r = mitl("check " + kPaper);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("meet\tF[50,55] (R1@(1,5) & R4@(1,5))"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("collab\tG[67,70] R1@(1,15)"), std::string::npos);
  EXPECT_NE(r.out.find("Eq. 8"), std::string::npos);
  EXPECT_NE(r.out.find("t_total"), std::string::npos);
}

TEST(Cli, EveryBadScenarioIsExitTwoNamingTheFile) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kRoot + "/tests/data/bad_scenarios")) {
    const Outcome r = mitl("check " + e.path().string());
    EXPECT_EQ(r.code, 2) << e.path() << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(e.path().filename().string()), std::string::npos) << e.path() << ": " << r.err;
    ++n;
  }
  EXPECT_GT(n, 15);
}

TEST(Cli, PlanJsonShapeAndRegion) {
  const Outcome r = mitl("plan " + kPaper + " --robot R4 --region-only --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"], "R4");
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_EQ(j["start_tick"], 0);
  EXPECT_EQ(j["path"].size(), 30u * 11 + 1);  // until the last window ends (30 units of 11 ticks)
  EXPECT_TRUE(j["conflict"].empty());
  EXPECT_TRUE(j.contains("synthesis_us"));
  for (const auto& c : j["path"]) EXPECT_GE(c[0].get<int>(), 10);  // W4 is rows 10..19
}

TEST(Cli, PlanInfeasibleNamesTheConflict) {
  const Outcome r = mitl("plan " + kPaper + " --robot R1 --json --mission " +
                         quote("G[0,10] R1@(0,0) & F[11,12] R1@(2,2) & G[20,30] R1@(1,3)"));
  EXPECT_EQ(r.code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["feasible"].get<bool>());
  ASSERT_EQ(j["conflict"].size(), 2u) << r.out;
  EXPECT_EQ(j["conflict"][0], "G[0,10] R1@(0,0)");
  EXPECT_EQ(j["conflict"][1], "F[11,12] R1@(2,2)");
}

TEST(Cli, PlanRefusesMissionWithOthersTerms) {
  const Outcome r = mitl("plan " + kPaper + " --robot R1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("meet"), std::string::npos) << r.err;
}

TEST(Cli, BadFormulasAreExitTwoWithCaret) {
  const std::string deep(100000, '(');
  for (const std::string& f : {std::string("F["), std::string("G[5,2] R1@(0,0)"), std::string("F[-1,2] R1@(0,0)"),
                               std::string("F[0,2] R1@(99,99)"), std::string("F[0,2] R9@(0,0)"),
                               std::string("F[0,1] R1@(0,0) | G[0,1] R1@(0,1)"), std::string("F[0,5] G[0,1] R1@(0,0)"),
                               std::string("F[0,5] (R1@(0,0) & R1@(0,1))"), std::string("F[0.5,1] R1@(0,0)"),
                               std::string("F[0,99999999999999999999] R1@(0,0)"), std::string("F[0,2] R1@W9.3"),
                               std::string("F[0,2] R1@W1.999"), std::string("!F[0,2] R1@(0,0)"), std::string("@@@"),
                               std::string("F[0,2] R1@(2,0)"), deep}) {
    const Outcome r = mitl("plan " + kPaper + " --robot R1 --mission " + quote(f));
    EXPECT_EQ(r.code, 2) << f.substr(0, 60) << "\n" << r.err.substr(0, 400);
    EXPECT_NE(r.err.find("--mission"), std::string::npos) << f.substr(0, 60) << ": " << r.err.substr(0, 400);
    EXPECT_NE(r.err.find('^'), std::string::npos) << f.substr(0, 60) << ": " << r.err.substr(0, 400);
  }
}

TEST(Cli, BadFlagsAreExitTwo) {
  EXPECT_EQ(mitl("plan " + kPaper + " --robot R1 --no-such-flag").code, 2);
  EXPECT_EQ(mitl("plan " + kPaper + " --robot R7 --mission 'F[0,1] R7@(0,0)'").code, 2);
  EXPECT_EQ(mitl("plan " + kPaper + " --robot R0").code, 2);
  EXPECT_EQ(mitl("plan /nonexistent.yaml --robot R1").code, 2);
  EXPECT_EQ(mitl("frobnicate").code, 2);
  EXPECT_EQ(mitl("sim " + kPaper + " --out /tmp/x --exchange sometimes").code, 2);
  EXPECT_EQ(mitl("").code, 2);
}

// Rule (issue 24): the habits people expect of a command line: --version; a misspelt
// subcommand or flag is bad input (exit 2) that names it and suggests the nearest; every
// option's default shows in --help; a directory given as a scenario says so.
TEST(Cli, VersionSuggestionsDefaultsAndDirectories) {
  const Outcome v = mitl("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("mitl-coord 0."), std::string::npos) << v.out;
  const Outcome chek = mitl("chek " + kPaper);
  EXPECT_EQ(chek.code, 2);
  EXPECT_NE(chek.err.find("unknown subcommand 'chek' (did you mean 'check'?)"), std::string::npos) << chek.err;
  const Outcome flag = mitl("sim " + kPaper + " --out /tmp/never --lookahed off");
  EXPECT_EQ(flag.code, 2);
  EXPECT_NE(flag.err.find("unknown flag --lookahed (did you mean --lookahead?)"), std::string::npos) << flag.err;
  const Outcome far = mitl("sim " + kPaper + " --out /tmp/never --zzzzzzzzzz");
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.err.find("unknown flag --zzzzzzzzzz"), std::string::npos) << far.err;
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
  const Outcome help = mitl("sim --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("in [1 - 100]=50"), std::string::npos) << "--journal-ms's default\n" << help.out;
  EXPECT_NE(help.out.find("=on"), std::string::npos) << "--lookahead's default\n" << help.out;
  const Outcome dir = mitl("check " + kRoot + "/deploy/scenarios");
  EXPECT_EQ(dir.code, 2);
  EXPECT_NE(dir.err.find("is a directory"), std::string::npos) << dir.err;
}

TEST(Cli, DecomposeJsonIsTableI) {
  const Outcome r = mitl("decompose " + kPaper + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["robots"];
  EXPECT_EQ(j["R1"]["independent_task"], "G[7,10] R1@(1,3) & G[50,55] R1@(1,5)");
  EXPECT_EQ(j["R1"]["requests"]["R4"], "F[50,55] R4@(1,5)");
  EXPECT_EQ(j["R2"]["requests"]["R1"], "G[67,70] R1@(1,15)");
  EXPECT_EQ(j["R3"]["requests"]["R2"], "G[60,65] R2@(16,15)");
  EXPECT_TRUE(j["R4"]["requests"].empty());
  EXPECT_GE(j["R1"]["syntheses"].get<int>(), 1);
}

TEST(Cli, CentralBaselineJson) {
  const Outcome r = mitl("plan " + kRoot + "/deploy/scenarios/two_robots_small.yaml --central --deadline-s 30 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_FALSE(j["timed_out"].get<bool>());
  EXPECT_EQ(j["paths"].size(), 2u);
  EXPECT_GT(j["states_explored"].get<long>(), 0);
  const Outcome t = mitl("plan " + kPaper + " --central --deadline-s 0.01 --json");
  EXPECT_EQ(t.code, 3) << t.out << t.err;
  EXPECT_TRUE(nlohmann::json::parse(t.out)["timed_out"].get<bool>());
  // In text the plan it found: per robot its cells from the ticks it changes, ending where the
  // JSON path ends.
  const Outcome text = mitl("plan " + kRoot + "/deploy/scenarios/two_robots_small.yaml --central --deadline-s 30");
  ASSERT_EQ(text.code, 0) << text.err;
  for (const auto& [robot, path] : j["paths"].items()) {
    const auto& last = path.back();
    const std::string end = "(" + std::to_string(last[0].get<int>()) + "," + std::to_string(last[1].get<int>()) + ") from tick";
    const auto line = text.out.find("\n" + robot + ": (");
    ASSERT_NE(line, std::string::npos) << text.out;
    const std::string row = text.out.substr(line + 1, text.out.find('\n', line + 1) - line - 1);
    EXPECT_NE(row.rfind(end), std::string::npos) << row;
  }
  // A search that takes seconds says how far it got, on stderr.
  const Outcome slow = mitl("plan " + kPaper + " --central --deadline-s 6");
  EXPECT_EQ(slow.code, 3) << slow.out << slow.err;
  EXPECT_NE(slow.err.find("joint states after 5 s (budget 6 s)"), std::string::npos) << slow.err;
}

TEST(Cli, SimPaperCaseStudyHolds) {
  const fs::path out = fs::temp_directory_path() / ("mitl_sim_" + std::to_string(::getpid()));
  const Outcome r = mitl("sim " + kPaper + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("verdict: all missions hold"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "trace.json"));
  fs::remove_all(out);
}


// Rule: `mitl sim S --tasks-from TRACE` runs the trace's tasks (the scenario's and any given
// live) in place of the scenario's: from the trace of a run of S, the same trace; a trace that
// lacks a task of S, or given to a scenario without a horizon, is bad input naming the flag.
TEST(Cli, SimTasksFromATraceGivesItsTrace) {
  const fs::path out = fs::temp_directory_path() / ("mitl_sim_tasks_" + std::to_string(::getpid()));
  const std::string online = kRoot + "/deploy/scenarios/case_study_online.yaml";
  ASSERT_EQ(mitl("sim " + online + " --out " + (out / "a").string()).code, 0);
  const Outcome b = mitl("sim " + online + " --out " + (out / "b").string() + " --tasks-from " + (out / "a" / "trace.json").string());
  ASSERT_EQ(b.code, 0) << b.out << b.err;
  auto load = [](const fs::path& p) {
    auto j = nlohmann::json::parse(std::ifstream(p));
    j.erase("run");
    return j;
  };
  EXPECT_EQ(load(out / "a" / "trace.json"), load(out / "b" / "trace.json"));
  // A trace without the scenario's tasks (the paper's run): not a trace of this scenario.
  ASSERT_EQ(mitl("sim " + kPaper + " --out " + (out / "p").string()).code, 0);
  const Outcome lacks = mitl("sim " + online + " --out " + (out / "c").string() + " --tasks-from " + (out / "p" / "trace.json").string());
  EXPECT_EQ(lacks.code, 2);
  EXPECT_NE(lacks.err.find("--tasks-from"), std::string::npos) << lacks.err;
  EXPECT_NE(lacks.err.find("lacks tasks[0]"), std::string::npos) << lacks.err;
  const Outcome no_horizon = mitl("sim " + kPaper + " --out " + (out / "d").string() + " --tasks-from " + (out / "a" / "trace.json").string());
  EXPECT_EQ(no_horizon.code, 2);
  EXPECT_NE(no_horizon.err.find("horizon"), std::string::npos) << no_horizon.err;
  fs::remove_all(out);
}

// --arrivals poisson:RATE: tasks drawn for the file from --seed; the scenario run is written
// to OUT/scenario.yaml, whose plain `mitl sim` gives the same trace; another seed other tasks;
// a scenario with tasks of its own and a malformed rate are exit 2 naming the flag.
TEST(Cli, SimArrivalsDrawsTasksAndWritesTheScenarioItRan) {
  const fs::path out = fs::temp_directory_path() / ("mitl_sim_arrivals_" + std::to_string(::getpid()));
  const Outcome a = mitl("sim " + kPaper + " --arrivals poisson:0.2 --seed 4 --out " + (out / "a").string());
  ASSERT_EQ(a.code == 0 || a.code == 1, true) << a.out << a.err;
  ASSERT_TRUE(fs::exists(out / "a" / "scenario.yaml"));
  const Outcome b = mitl("sim " + (out / "a" / "scenario.yaml").string() + " --seed 4 --out " + (out / "b").string());
  EXPECT_EQ(b.code, a.code) << b.out << b.err;
  auto load = [](const fs::path& p) {
    auto j = nlohmann::json::parse(std::ifstream(p));
    j.erase("run");
    return j;
  };
  const auto ta = load(out / "a" / "trace.json");
  EXPECT_GT(ta["tasks"].size(), 3u);
  EXPECT_EQ(ta, load(out / "b" / "trace.json"));
  ASSERT_EQ(mitl("sim " + kPaper + " --arrivals poisson:0.2 --seed 5 --out " + (out / "c").string()).code == 2, false);
  EXPECT_NE(ta["tasks"], load(out / "c" / "trace.json")["tasks"]);
  const Outcome own = mitl("sim " + kRoot + "/deploy/scenarios/case_study_online.yaml --arrivals poisson:0.2 --out " +
                           (out / "d").string());
  EXPECT_EQ(own.code, 2);
  EXPECT_NE(own.err.find("--arrivals"), std::string::npos) << own.err;
  const Outcome bad = mitl("sim " + kPaper + " --arrivals poisson:fast --out " + (out / "e").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("is not poisson:RATE"), std::string::npos) << bad.err;
  fs::remove_all(out);
}

/// A 5x5 region where R1 must visit all 24 other cells by tick `deadline` (24 moves needed).
std::string tour_scenario(int deadline) {
  std::string terms;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c)
      if (r || c)
        terms += (terms.empty() ? "" : " & ") + std::string("F[0,") + std::to_string(deadline) + "] R1@(" +
                 std::to_string(r) + "," + std::to_string(c) + ")";
  const fs::path p = fs::temp_directory_path() / ("mitl_cli_tour_" + std::to_string(deadline) + "_" +
                                                 std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << "name: tour\nticks_per_unit: 1\nmap: |\n  .....\n  .....\n  .....\n  .....\n  .....\n"
                   << "regions:\n  A: {rows: [0, 4], cols: [0, 4]}\nrobots:\n"
                   << "  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1, mission: \"" << terms << "\"}\n";
  return p.string();
}

// 24 F terms are beyond the exact planner's limit (20): no exception anywhere. The tight tour
// is found by the anytime search; one step less is infeasible but beyond what the search can
// prove in its budget, which is exit 3 ("unknown") for `mitl plan`, a warning for `mitl
// check`, and a robot that reports "no solution (unknown)" in `mitl sim` (exit 1, a trace).
TEST(Cli, MoreThanTwentyFTermsAreNeverACrash) {
  const std::string easy = tour_scenario(24), hard = tour_scenario(23);
  const Outcome found = mitl("plan " + easy + " --robot R1 --json");
  ASSERT_EQ(found.code, 0) << found.err;
  EXPECT_EQ(nlohmann::json::parse(found.out)["earliest"], false);
  const Outcome unknown = mitl("plan " + hard + " --robot R1");
  EXPECT_EQ(unknown.code, 3) << unknown.out << unknown.err;
  EXPECT_NE(unknown.err.find("unknown"), std::string::npos) << unknown.err;
  const Outcome check = mitl("check " + hard);
  EXPECT_EQ(check.code, 0) << check.err;
  EXPECT_NE(check.out.find("warning: R1 has 24 own F terms"), std::string::npos) << check.out;
  const fs::path out = fs::temp_directory_path() / ("mitl_cli_tour_out_" + std::to_string(::getpid()));
  for (const auto& [file, want] : {std::pair{easy, 0}, std::pair{hard, 1}}) {
    const Outcome sim = mitl("sim " + file + " --out " + out.string());
    EXPECT_EQ(sim.code, want) << sim.out << sim.err;
    EXPECT_TRUE(fs::exists(out / "trace.json"));
  }
  fs::remove_all(out);
  fs::remove(easy);
  fs::remove(hard);
}

// The stress family of the soundness property, as a user runs it: `mitl check` accepts every
// scenario, `mitl sim` exits 0 or 1 (never 2, 3 or a crash) and always writes a trace.
TEST(Cli, SimOnStressScenariosExitsZeroOrOneWithATrace) {
  const fs::path dir = fs::temp_directory_path() / ("mitl_cli_stress_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int ones = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const fs::path file = dir / ("s" + std::to_string(seed) + ".yaml");
    std::ofstream(file) << mitl::testing::soundness_scenario_yaml(seed * 7919);
    EXPECT_EQ(mitl("check " + file.string()).code, 0) << file;
    const Outcome sim = mitl("sim " + file.string() + " --out " + (dir / "out").string());
    EXPECT_TRUE(sim.code == 0 || sim.code == 1) << file << " exit " << sim.code << "\n" << sim.out << sim.err;
    EXPECT_TRUE(fs::exists(dir / "out" / "trace.json")) << file;
    fs::remove_all(dir / "out");
    ones += sim.code == 1;
  }
  EXPECT_GT(ones, 0);  // the family is not all easy
  fs::remove_all(dir);
}

}  // namespace

namespace {

std::string slurp_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

/// The trace without "run" (which says the run was resumed, and its wall time).
nlohmann::json without_run(const fs::path& trace) {
  auto j = nlohmann::json::parse(slurp_text(trace));
  j.erase("run");
  return j;
}

// A `mitl sim` killed half-way leaves a journal; `mitl trace` rebuilds a checked trace from it
// and `mitl sim --resume DIR` continues the run to the trace of the run without the kill.
TEST(Cli, JournalOfACutRunIsTracedAndResumedToTheUninterruptedTrace) {
  const fs::path dir = fs::temp_directory_path() / ("mitl_cli_resume_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path scenario = dir / "g.yaml";
  ASSERT_EQ(mitl("generate --robots 16 --seed 5 --out " + scenario.string()).code, 0);
  ASSERT_EQ(mitl("sim " + scenario.string() + " --out " + (dir / "full").string() + " --journal-ms 1").code, 0);
  const std::string journal = slurp_text(dir / "full" / "run.mcap");
  ASSERT_GT(journal.size(), 1000u);
  const auto whole = without_run(dir / "full" / "trace.json");
  int resumed = 0;
  for (const double at : {0.2, 0.5, 0.8, 0.97}) {
    const fs::path cut = dir / ("cut" + std::to_string(resumed));
    fs::create_directories(cut);
    std::ofstream(cut / "run.mcap", std::ios::binary) << journal.substr(0, static_cast<std::size_t>(at * journal.size()));
    const Outcome t = mitl("trace " + cut.string() + " --check");
    if (t.code == 2) {
      EXPECT_NE(t.err.find("before the run started"), std::string::npos) << t.err;
      continue;
    }
    EXPECT_TRUE(t.code == 0 || t.code == 1) << t.out << t.err;
    EXPECT_NE(t.out.find("check: the trace obeys every rule"), std::string::npos) << t.out << t.err;
    const Outcome r = mitl("sim --resume " + cut.string());
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("resuming the run of"), std::string::npos) << r.out;
    EXPECT_EQ(without_run(cut / "trace.json"), whole) << "resumed from " << at << " of the journal";
    EXPECT_TRUE(fs::exists(cut / "run.prev.mcap"));
    // The resumed run's own journal is complete and rebuilds its trace byte for byte.
    const Outcome again = mitl("trace " + (cut / "run.mcap").string() + " --out " + (cut / "again.json").string());
    EXPECT_EQ(again.code, 0) << again.err;
    EXPECT_EQ(slurp_text(cut / "again.json"), slurp_text(cut / "trace.json"));
    ++resumed;
  }
  EXPECT_GE(resumed, 3);
  // Bad input: nothing to resume, both a scenario and --resume, a complete run.
  EXPECT_EQ(mitl("sim --resume " + (dir / "nowhere").string()).code, 2);
  EXPECT_EQ(mitl("sim " + scenario.string() + " --resume " + (dir / "full").string()).code, 2);
  const Outcome done = mitl("sim --resume " + (dir / "full").string());
  EXPECT_EQ(done.code, 0);
  EXPECT_NE(done.err.find("nothing to resume"), std::string::npos) << done.err;
  fs::remove_all(dir);
}

}  // namespace
