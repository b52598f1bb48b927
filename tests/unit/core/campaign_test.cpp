// Tests of experiment campaigns (core/include/mitl/experiment/): the parser and its
// diagnostics, matrix expansion, run ids, command lines, run metrics and the results files.
#include "mitl/experiment/campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>
#include <sstream>
#include <string>

#include "mitl/agents/make_agent.hpp"
#include "mitl/experiment/experiment_summary.hpp"
#include "mitl/experiment/results_table.hpp"
#include "mitl/experiment/run_matrix.hpp"
#include "mitl/experiment/run_metrics.hpp"
#include "mitl/experiment/run_result.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/trace/trace_reader.hpp"
#include "mitl/world/lockstep.hpp"
#include "support/campaign_text.hpp"

namespace {

namespace fs = std::filesystem;
using mitl::Campaign;
using mitl::FaultKind;
using mitl::parse_campaign;
using mitl::RunConfig;

const std::string kSource = MITL_SOURCE_DIR;

using mitl::testing::parse_ok;

// A temporary directory with files in it, removed afterwards.
struct TempDir {
  fs::path dir;
  TempDir() {
    char tmpl[] = "/tmp/mitl-campaign-XXXXXX";
    dir = ::mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

using mitl::testing::kGood;

// ---- parsing ---------------------------------------------------------------------------------

TEST(Campaign, ParsesEveryKey) {
  const Campaign c = parse_ok(kGood);
  EXPECT_EQ(c.name, "small");
  ASSERT_EQ(c.scenarios.size(), 2u);
  EXPECT_EQ(c.scenarios[0].written, "a/one.yaml");
  EXPECT_EQ(c.scenarios[0].label, "one");
  EXPECT_EQ(c.scenarios[1].line, 2);
  EXPECT_EQ(c.mode, mitl::RunMode::Sim);
  EXPECT_EQ(c.transports, std::vector<std::string>{"in-memory"});
  EXPECT_EQ(c.exchanges, (std::vector<std::string>{"paper", "eager"}));
  EXPECT_EQ(c.lookaheads, std::vector<std::string>{"on"});
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_EQ(c.faults[0].kind, FaultKind::Loss);
  ASSERT_EQ(c.faults[0].values.size(), 2u);
  EXPECT_EQ(c.faults[0].values[1].faults.at(0).loss, 0.25);
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{7, 3}));
  EXPECT_EQ(c.jobs, 3);
  EXPECT_EQ(c.timeout_s, 12.5);
}

TEST(Campaign, DefaultsAndSeedCount) {
  const Campaign c = parse_ok("scenarios: s.yaml\nmode: sim\nseeds: 4\n");
  EXPECT_EQ(c.name, "c");  // the file's stem
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(c.exchanges, std::vector<std::string>{""});  // the scenario's own
  EXPECT_EQ(c.agile_strategies, std::vector<std::string>{""});
  EXPECT_TRUE(c.faults.empty());
  EXPECT_FALSE(c.jobs.has_value());
}

TEST(Campaign, LaunchFaultsInTheLaunchGrammar) {
  const Campaign c = parse_ok(R"(scenarios: s.yaml
mode: launch
transport: [fastdds, cyclone, mixed]
lookahead: [on, off]
faults:
  kill: [none, R3@20, [R3@20, R0@5.5]]
  stall: R1@10:5
  delay: [R2:3]
  loss: 0.1
seeds: 2
deadline_ms: 500
)");
  EXPECT_EQ(c.transports, (std::vector<std::string>{"fastdds", "cyclone", "mixed"}));
  EXPECT_EQ(c.lookaheads, (std::vector<std::string>{"on", "off"}));
  ASSERT_EQ(c.faults.size(), 4u);
  EXPECT_EQ(c.faults[0].kind, FaultKind::Kill);  // file order
  ASSERT_EQ(c.faults[0].values.size(), 3u);
  EXPECT_TRUE(c.faults[0].values[0].faults.empty());
  EXPECT_EQ(c.faults[0].values[0].text(), "none");
  EXPECT_EQ(c.faults[0].values[2].text(), "R3@20+R0@5.5");
  EXPECT_EQ(c.faults[0].values[2].faults[1].at, 5.5);
  const mitl::FaultSpec& stall = c.faults[1].values.at(0).faults.at(0);
  EXPECT_EQ(stall.robot, "R1");
  EXPECT_EQ(stall.at, 10);
  EXPECT_EQ(stall.seconds, 5);
  EXPECT_EQ(c.faults[2].values.at(0).faults.at(0).ticks, 3);
  EXPECT_EQ(c.deadline_ms, 500);
  EXPECT_EQ(mitl::fault_argument(stall), "stall:R1@10:5");
}

TEST(Campaign, LossValuesHaveOneSpelling) {
  const Campaign c = parse_ok("scenarios: s.yaml\nmode: sim\nfaults: {loss: [0.10, 0.5]}\nseeds: 1\n");
  EXPECT_EQ(c.faults[0].values[0].text(), "0.1");
}

using mitl::testing::BadCase;

class BadCampaign : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCampaign, NamesLineAndKey) { mitl::testing::expect_names_line_and_key(GetParam()); }

const std::string kHead = "scenarios: s.yaml\n";  // line 1

INSTANTIATE_TEST_SUITE_P(
    Cases, BadCampaign,
    ::testing::Values(
        BadCase{"unknown_key", kHead + "mode: sim\nseeds: 1\nmod: sim\n", 4, "mod", "unknown key 'mod'"},
        BadCase{"missing_mode", kHead + "seeds: 1\n", 1, "mode", "missing required key 'mode'"},
        BadCase{"missing_seeds", kHead + "mode: sim\n", 1, "seeds", "missing required key 'seeds'"},
        BadCase{"missing_scenarios", "mode: sim\nseeds: 1\n", 1, "scenarios", "missing required key 'scenarios'"},
        BadCase{"bad_mode", kHead + "mode: simulate\nseeds: 1\n", 2, "mode", "must be one of sim, launch"},
        BadCase{"sim_cannot_kill", kHead + "mode: sim\nfaults:\n  loss: 0.1\n  kill: R3@20\nseeds: 1\n", 5,
                "faults.kill", "mode sim cannot realise a kill fault"},
        BadCase{"sim_cannot_stall", kHead + "mode: sim\nfaults:\n  stall: [R1@10:5]\nseeds: 1\n", 4, "faults.stall",
                "cannot realise"},
        BadCase{"sim_cannot_delay", kHead + "mode: sim\nfaults: {delay: [R2:3]}\nseeds: 1\n", 3, "faults.delay",
                "cannot realise"},
        BadCase{"sim_has_no_transport", kHead + "mode: sim\ntransport: fastdds\nseeds: 1\n", 3, "transport",
                "for mode launch only"},
        BadCase{"sim_has_no_deadline", kHead + "mode: sim\nseeds: 1\ndeadline_ms: 100\n", 4, "deadline_ms",
                "only for mode launch"},
        BadCase{"bad_agile_strategy", kHead + "mode: sim\nagile_strategy: [partition, relay]\nseeds: 1\n", 3,
                "agile_strategy[1]", "must be one of partition, staggered"},
        BadCase{"bad_transport", kHead + "mode: launch\ntransport: [fastdds, zenoh]\nseeds: 1\n", 3, "transport[1]",
                "must be one of fastdds, cyclone, mixed"},
        BadCase{"loss_above_one", kHead + "mode: sim\nfaults:\n  loss: [0, 1.5]\nseeds: 1\n", 4, "faults.loss[1]",
                "between 0 and 1"},
        BadCase{"loss_not_a_number", kHead + "mode: sim\nfaults:\n  loss: [lots]\nseeds: 1\n", 4, "faults.loss[0]",
                "expected loss PROBABILITY"},
        BadCase{"loss_list_in_a_run", kHead + "mode: sim\nfaults:\n  loss: [[0.1, 0.2]]\nseeds: 1\n", 4,
                "faults.loss[0]", "one loss probability"},
        BadCase{"duplicate_loss", kHead + "mode: sim\nfaults:\n  loss: [0.1, 0.10]\nseeds: 1\n", 4, "faults.loss[1]",
                "duplicate value 0.1"},
        BadCase{"kill_grammar", kHead + "mode: launch\nfaults:\n  kill: [R3@20, R3]\nseeds: 1\n", 4, "faults.kill[1]",
                "expected kill ROBOT@TIME"},
        BadCase{"stall_grammar", kHead + "mode: launch\nfaults:\n  stall: R1@10\nseeds: 1\n", 4, "faults.stall",
                "expected stall ROBOT@TIME:SECONDS"},
        BadCase{"delay_fraction", kHead + "mode: launch\nfaults:\n  delay: R2:1.5\nseeds: 1\n", 4, "faults.delay",
                "whole number of ticks"},
        BadCase{"unknown_fault", kHead + "mode: launch\nfaults:\n  explode: [R1]\nseeds: 1\n", 4, "faults.explode",
                "unknown key 'explode'"},
        BadCase{"faults_not_a_map", kHead + "mode: sim\nfaults: [loss]\nseeds: 1\n", 3, "faults", "must be a mapping"},
        BadCase{"empty_list", kHead + "mode: sim\nexchange: []\nseeds: 1\n", 3, "exchange", "must not be an empty list"},
        BadCase{"bad_exchange", kHead + "mode: sim\nexchange: [paper, fast]\nseeds: 1\n", 3, "exchange[1]",
                "must be one of paper, eager"},
        BadCase{"duplicate_exchange", kHead + "mode: sim\nexchange: [paper, paper]\nseeds: 1\n", 3, "exchange[1]",
                "duplicate value"},
        BadCase{"bad_lookahead", kHead + "mode: sim\nlookahead: maybe\nseeds: 1\n", 3, "lookahead", "must be one of on, off"},
        BadCase{"zero_seeds", kHead + "mode: sim\nseeds: 0\n", 3, "seeds", "between 1 and"},
        BadCase{"negative_seed", kHead + "mode: sim\nseeds: [1, -2]\n", 3, "seeds[1]", "must be between 0"},
        BadCase{"duplicate_seed", kHead + "mode: sim\nseeds:\n  - 1\n  - 1\n", 5, "seeds[1]", "duplicate value 1"},
        BadCase{"seeds_a_map", kHead + "mode: sim\nseeds: {n: 3}\n", 3, "seeds", "number of seeds"},
        BadCase{"bad_jobs", kHead + "mode: sim\nseeds: 1\njobs: 0\n", 4, "jobs", "between 1 and 256"},
        BadCase{"bad_timeout", kHead + "mode: sim\nseeds: 1\ntimeout_s: 0\n", 4, "timeout_s", "positive"},
        BadCase{"empty_name", kHead + "mode: sim\nseeds: 1\nname: ''\n", 4, "name", "1 to 200"},
        BadCase{"duplicate_scenario_stem", "scenarios: [a/s.yaml, b/s.yaml]\nmode: sim\nseeds: 1\n", 1, "scenarios[1]",
                "duplicate value 's'"},
        BadCase{"duplicate_key", kHead + "mode: sim\nseeds: 1\nmode: launch\n", 4, "mode", "duplicate key"},
        BadCase{"too_many_runs", kHead + "mode: sim\nfaults: {loss: [0, 0.1, 0.2, 0.3]}\nseeds: 30000\n", 4, "seeds",
                "expands to 120000 runs"},
        BadCase{"yaml_syntax", kHead + "mode: [sim\nseeds: 1\n", 3, "", "YAML syntax error"},
        BadCase{"not_a_mapping", "- scenarios\n", 1, "", "must be a mapping"},
        BadCase{"empty", "# nothing\n", 1, "", "the campaign is empty"},
        BadCase{"two_documents", kHead + "mode: sim\nseeds: 1\n---\nmode: sim\n", 4, "", "exactly one YAML document"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Campaign, LoadResolvesScenariosAndChecksRobots) {
  TempDir t;
  fs::create_directories(t.dir / "exp");
  fs::copy_file(kSource + "/deploy/scenarios/two_robots_small.yaml", t.dir / "two.yaml");
  const std::string good = t.write("exp/good.yaml", "scenarios: ../two.yaml\nmode: launch\nfaults:\n  kill: R2@3\nseeds: 1\n");
  auto c = mitl::load_campaign_file(good);
  ASSERT_TRUE(c.ok()) << c.error().format();
  EXPECT_EQ(c->scenarios[0].path, (t.dir / "two.yaml").string());
  EXPECT_EQ(c->scenarios[0].exchange, "paper");
  EXPECT_EQ(c->scenarios[0].mission_robots, (std::vector<std::string>{"R1", "R2"}));
  EXPECT_EQ(c->scenarios[0].ticks_per_unit, 5);

  const std::string robot = t.write("exp/robot.yaml", "scenarios: ../two.yaml\nmode: launch\nfaults:\n  kill: [R2@3, R9@3]\nseeds: 1\n");
  auto r = mitl::load_campaign_file(robot);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().line, 4);
  EXPECT_EQ(r.error().key, "faults.kill");
  EXPECT_NE(r.error().message.find("no robot named 'R9'"), std::string::npos) << r.error().format();

  const std::string missing = t.write("exp/missing.yaml", "mode: sim\nseeds: 1\nscenarios:\n  - ../two.yaml\n  - ../nope.yaml\n");
  auto m = mitl::load_campaign_file(missing);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().line, 5);
  EXPECT_EQ(m.error().key, "scenarios[1]");
  EXPECT_NE(m.error().message.find("does not load"), std::string::npos) << m.error().format();

  auto none = mitl::load_campaign_file((t.dir / "absent.yaml").string());
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("cannot open campaign file"), std::string::npos);
}

TEST(Campaign, ShippedCampaignsLoad) {
  for (const char* name : {"loss_sweep.yaml", "kill_stall_launch.yaml"}) {
    auto c = mitl::load_campaign_file(kSource + "/deploy/experiments/" + name);
    ASSERT_TRUE(c.ok()) << name << ": " << c.error().format();
  }
  auto loss = mitl::load_campaign_file(kSource + "/deploy/experiments/loss_sweep.yaml");
  EXPECT_EQ(mitl::expand(loss.value()).size(), 6u * 30u);
  EXPECT_EQ(loss->mode, mitl::RunMode::Sim);
}

// ---- expansion and ids -----------------------------------------------------------------------

TEST(RunMatrix, ExpandsInDocumentedOrder) {
  const Campaign c = parse_ok(kGood);
  const std::vector<RunConfig> runs = mitl::expand(c);
  ASSERT_EQ(runs.size(), 2u * 2u * 2u * 2u);
  // scenarios, exchange, loss, seeds (innermost), each in file order.
  std::vector<std::string> order;
  for (const RunConfig& r : runs) {
    order.push_back(c.scenarios[r.scenario].label + "/" + r.exchange + "/" + r.faults.at(0).text() + "/" +
                    std::to_string(r.seed));
    EXPECT_EQ(r.index, order.size() - 1);
  }
  const std::vector<std::string> expected = {
      "one/paper/0/7",  "one/paper/0/3",  "one/paper/0.25/7", "one/paper/0.25/3", "one/eager/0/7",  "one/eager/0/3",
      "one/eager/0.25/7", "one/eager/0.25/3", "two/paper/0/7",  "two/paper/0/3",  "two/paper/0.25/7", "two/paper/0.25/3",
      "two/eager/0/7",  "two/eager/0/3",  "two/eager/0.25/7", "two/eager/0.25/3"};
  EXPECT_EQ(order, expected);
  // One cell per configuration without the seed.
  EXPECT_EQ(runs[0].cell_key, runs[1].cell_key);
  EXPECT_NE(runs[0].cell_key, runs[2].cell_key);
}

TEST(RunMatrix, FaultAxesTurnLastFastest) {
  const Campaign c = parse_ok(
      "scenarios: s.yaml\nmode: launch\nfaults:\n  kill: [none, R3@20]\n  stall: [none, R1@1:2, R1@2:2]\nseeds: 1\n");
  std::vector<std::string> order;
  for (const RunConfig& r : mitl::expand(c)) order.push_back(r.faults[0].text() + "|" + r.faults[1].text());
  EXPECT_EQ(order, (std::vector<std::string>{"none|none", "none|R1@1:2", "none|R1@2:2", "R3@20|none", "R3@20|R1@1:2",
                                             "R3@20|R1@2:2"}));
}

TEST(RunMatrix, RunIdsAreStableAndUnique) {
  const Campaign c = parse_ok(kGood);
  const std::vector<RunConfig> runs = mitl::expand(c);
  std::set<std::string> ids;
  for (const RunConfig& r : runs) {
    ids.insert(r.id);
    EXPECT_EQ(r.id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-@+="),
              std::string::npos)
        << r.id;
  }
  EXPECT_EQ(ids.size(), runs.size());
  // The id is a function of the configuration alone: the same in a campaign that lists more
  // values, fewer, or in another order.
  const Campaign other = parse_ok(R"(scenarios: [b/two.yaml, a/one.yaml]
mode: sim
seeds: [3, 9, 7]
faults: {loss: [0.25, 0.5, 0]}
exchange: [eager, paper]
)");
  std::map<std::string, std::string> by_config;
  for (const RunConfig& r : mitl::expand(other)) by_config[r.config_key] = r.id;
  for (const RunConfig& r : runs) {
    ASSERT_TRUE(by_config.count(r.config_key)) << r.config_key;
    EXPECT_EQ(by_config[r.config_key], r.id);
  }
  // And the same in every build: a pinned example.
  EXPECT_EQ(runs[2].config_key, "scenario=a/one.yaml;mode=sim;transport=in-memory;exchange=paper;lookahead=on;loss=0.25;seed=7");
  EXPECT_EQ(runs[2].id, "one-paper-loss0.25-s7-" + [&] {
              char buf[9];
              std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(mitl::fnv1a64(runs[2].config_key) & 0xffffffffu));
              return std::string(buf);
            }());
  EXPECT_EQ(mitl::fnv1a64(""), 14695981039346656037ull);
  EXPECT_EQ(mitl::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
}

TEST(RunMatrix, CommandLines) {
  Campaign sim = parse_ok("scenarios: s.yaml\nmode: sim\nexchange: eager\nfaults: {loss: 0.3}\nseeds: [5]\n");
  const std::vector<RunConfig> s = mitl::expand(sim);
  EXPECT_EQ(mitl::run_arguments(sim, s[0], "OUT"),
            (std::vector<std::string>{"sim", "s.yaml", "--out", "OUT", "--exchange", "eager", "--lookahead", "on",
                                      "--seed", "5", "--loss", "0.3"}));
  Campaign launch = parse_ok(
      "scenarios: s.yaml\nmode: launch\nfaults: {kill: [[R3@20, R1@2]], delay: R2:3}\nseeds: 1\ndeadline_ms: 900\n");
  launch.scenarios[0].exchange = "paper";  // as load_campaign_file() would fill it in
  const std::vector<RunConfig> l = mitl::expand(launch);
  EXPECT_EQ(mitl::run_arguments(launch, l[0], "OUT"),
            (std::vector<std::string>{"launch", "s.yaml", "--out", "OUT", "--exchange", "paper", "--lookahead", "on",
                                      "--seed", "1", "--transport", "fastdds", "--deadline-ms", "900", "--fault",
                                      "kill:R3@20", "--fault", "kill:R1@2", "--fault", "delay:R2:3"}));
}

// agile_strategy is an axis like exchange; without the key nothing about it changes (ids,
// command lines, columns), so campaigns written before it keep their results.
TEST(RunMatrix, AgileStrategyAxis) {
  Campaign c = parse_ok("scenarios: s.yaml\nmode: launch\nagile_strategy: [partition, staggered]\nseeds: 1\n");
  c.scenarios[0].exchange = "paper";
  EXPECT_EQ(c.agile_strategies, (std::vector<std::string>{"partition", "staggered"}));
  const std::vector<RunConfig> runs = mitl::expand(c);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].agile_strategy, "staggered");
  EXPECT_NE(runs[0].id, runs[1].id);
  EXPECT_NE(runs[1].id.find("-staggered-"), std::string::npos) << runs[1].id;
  EXPECT_EQ(mitl::run_arguments(c, runs[1], "OUT"),
            (std::vector<std::string>{"launch", "s.yaml", "--out", "OUT", "--exchange", "paper", "--agile-strategy",
                                      "staggered", "--lookahead", "on", "--seed", "1", "--transport", "fastdds"}));
  const std::vector<std::string> cols = mitl::result_columns(c);
  const auto at = std::find(cols.begin(), cols.end(), "agile_strategy");
  ASSERT_NE(at, cols.end());
  EXPECT_EQ(*(at - 1), "exchange");
  const auto axes = mitl::swept_axes(c);
  EXPECT_TRUE(std::any_of(axes.begin(), axes.end(), [](const auto& a) { return a.name == "agile_strategy"; }));

  Campaign plain = parse_ok("scenarios: s.yaml\nmode: launch\nseeds: 1\n");
  plain.scenarios[0].exchange = "paper";
  const std::vector<RunConfig> p = mitl::expand(plain);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].agile_strategy, "");
  EXPECT_EQ(p[0].config_key.find("agile_strategy"), std::string::npos) << p[0].config_key;
  const std::vector<std::string> args = mitl::run_arguments(plain, p[0], "OUT");
  EXPECT_EQ(std::find(args.begin(), args.end(), "--agile-strategy"), args.end());
  const std::vector<std::string> plain_cols = mitl::result_columns(plain);
  EXPECT_EQ(std::find(plain_cols.begin(), plain_cols.end(), "agile_strategy"), plain_cols.end());
}

// ---- metrics and results ---------------------------------------------------------------------

// The paper's case study in one process, its trace read back as `mitl experiment` reads it.
mitl::TraceFile case_study_trace(double loss, std::uint64_t seed) {
  auto sc = mitl::load_scenario_file(kSource + "/deploy/scenarios/paper_case_study.yaml");
  EXPECT_TRUE(sc.ok());
  mitl::WorldFaults faults;
  faults.loss = loss;
  faults.seed = seed;
  mitl::World world(sc.value(), faults);
  mitl::InMemoryBus bus = mitl::in_memory_bus_for(sc.value());
  const mitl::LoopStats stats = mitl::run_world(world, bus, {});
  const std::string run = R"({"transport": "in-memory", "rounds": )" + std::to_string(stats.rounds) + "}";
  auto t = mitl::read_trace(mitl::write_trace(sc.value(), world.recording(), mitl::RunInfo{run}));
  EXPECT_TRUE(t.ok());
  return std::move(t).value();
}

TEST(RunMetrics, MeasuresTheCaseStudy) {
  const mitl::TraceFile t = case_study_trace(0.3, 3);
  const mitl::RunMetrics m = mitl::measure_run(t, {});
  EXPECT_TRUE(m.all_held);
  EXPECT_EQ(m.verdict.size(), 4u);
  EXPECT_GT(m.collected, 0);
  EXPECT_EQ(m.delivered, m.accepted + m.rejected);
  ASSERT_TRUE(m.exchange_end.has_value());
  // The last event that carried something new: a replan, the first copy of a message, the
  // first ack of one. Under 30 % loss some retry or duplicate ack comes later and must not count.
  mitl::Tick last = -1, last_any = -1;
  std::set<std::tuple<int, std::string, std::uint32_t>> first;
  for (const mitl::TraceEvent& e : t.recording.events) {
    const bool message = e.type == mitl::EventKind::Collect || e.type == mitl::EventKind::Deliver;
    const bool ack = e.type == mitl::EventKind::Ack;
    if (ack && t.scenario.robot(e.to)->kind != mitl::RobotKind::Agile) continue;  // a collected bundle's ack
    if (!message && !ack && e.type != mitl::EventKind::Replan) continue;
    last_any = std::max(last_any, e.tick);
    const bool fresh = message ? first.insert({static_cast<int>(e.type), e.from, e.seq}).second
                       : ack   ? first.insert({-1, e.from + ">" + e.to, e.ack_seq}).second
                               : true;
    if (fresh) last = std::max(last, e.tick);
  }
  EXPECT_EQ(*m.exchange_end, last);
  EXPECT_LE(last, last_any);
  EXPECT_DOUBLE_EQ(*m.exchange_time, static_cast<double>(last) / t.scenario.ticks_per_unit);
  EXPECT_GT(m.lost_to_fault, 0);
  EXPECT_TRUE(m.rounds.has_value());  // read from "run"
  EXPECT_FALSE(m.agent_steps.has_value());
  EXPECT_TRUE(m.dropped.empty());
  EXPECT_FALSE(m.detection_latency.has_value());
}

// Issue 24: a retry or a late duplicate ack does not move the exchange's end (with --loss 0.5
// --seed 16 the summary said t=62.36 while the last delivery was at tick 171).
TEST(RunMetrics, RetriesAndDuplicateAcksDoNotMoveTheExchangeEnd) {
  const mitl::TraceFile t = case_study_trace(0, 1);
  mitl::Recording rec = t.recording;
  auto copy_of = [&](mitl::EventKind kind) {
    for (auto it = rec.events.rbegin(); it != rec.events.rend(); ++it)
      if (it->type == kind) return *it;
    ADD_FAILURE() << "no " << mitl::to_string(kind) << " event";
    return mitl::TraceEvent{};
  };
  const std::optional<mitl::Tick> end = mitl::exchange_end_tick(t.scenario, rec);
  ASSERT_TRUE(end.has_value());
  // Far later: the same ack again, and the last delivery's bundle sent again.
  mitl::TraceEvent ack = copy_of(mitl::EventKind::Ack), deliver = copy_of(mitl::EventKind::Deliver);
  // ... and the first ack that reaches a heavy robot for its bundle, collected long before.
  mitl::TraceEvent bundle_ack = ack;
  bundle_ack.from = "R0";
  bundle_ack.to = "R1";
  bundle_ack.ack_seq = 777;
  bundle_ack.tick = *end + 400;
  rec.events.push_back(bundle_ack);
  ack.tick = deliver.tick = *end + 500;
  rec.events.push_back(ack);
  rec.events.push_back(deliver);
  EXPECT_EQ(mitl::exchange_end_tick(t.scenario, rec), end);
  // A message that is new does move it.
  deliver.seq += 1000;
  rec.events.push_back(deliver);
  EXPECT_EQ(mitl::exchange_end_tick(t.scenario, rec), std::optional<mitl::Tick>(*end + 500));
}

TEST(RunMetrics, DetectionLatencyFromTheDropEvent) {
  mitl::TraceFile t = case_study_trace(0, 1);
  const int k = t.scenario.ticks_per_unit;
  // A kill of R3 at t=20 and a drop of R3 four ticks after the tick it fires at.
  const long long at = mitl::fault_tick(20, k);
  mitl::TraceEvent drop;
  drop.tick = at + 4;
  drop.type = mitl::EventKind::Drop;
  drop.robot = "R3";
  drop.reason = "missed deadline";
  t.recording.events.push_back(drop);
  auto kill = mitl::parse_fault(FaultKind::Kill, "R3@20");
  auto stall = mitl::parse_fault(FaultKind::Stall, "R1@10:5");
  const mitl::RunMetrics m = mitl::measure_run(t, {kill.value(), stall.value()});
  EXPECT_EQ(m.process_faults, 2);
  EXPECT_EQ(m.faults_detected, 1);  // R1 was never dropped
  ASSERT_TRUE(m.detection_latency.has_value());
  EXPECT_DOUBLE_EQ(*m.detection_latency, 4.0 / k);
  EXPECT_EQ(m.dropped, std::vector<std::string>{"R3"});
}

TEST(RunResult, RoundTripsThroughResultJson) {
  const Campaign c = parse_ok(kGood);
  const std::vector<RunConfig> runs = mitl::expand(c);
  mitl::RunResult r;
  r.id = runs[3].id;
  r.config_key = runs[3].config_key;
  r.metrics = mitl::measure_run(case_study_trace(0.1, 2), {});
  r.exit_code = 0;
  r.status = mitl::status_of(0, r.metrics);
  r.wall_s = 0.1 + 0.2;  // not exactly representable: must still read back the same
  r.trace = "runs/x/trace.json";
  r.command = {"sim", "s.yaml"};
  const std::string text = mitl::write_run_result(r);
  auto back = mitl::read_run_result(text, runs[3]);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(mitl::write_run_result(back.value()), text);
  EXPECT_EQ(back->wall_s, r.wall_s);
  EXPECT_EQ(back->status, mitl::RunStatus::Held);
  // Written for another configuration: refused (the run must run again).
  EXPECT_FALSE(mitl::read_run_result(text, runs[4]).ok());
  EXPECT_FALSE(mitl::read_run_result("{", runs[3]).ok());
  EXPECT_FALSE(mitl::read_run_result(R"({"format": "mitl-experiment-run/1"})", runs[3]).ok());
}

TEST(ResultsTable, RowsInMatrixOrderWithTheDocumentedColumns) {
  TempDir t;
  fs::copy_file(kSource + "/deploy/scenarios/two_robots_small.yaml", t.dir / "two.yaml");
  auto loaded = mitl::load_campaign_file(
      t.write("c.yaml", "scenarios: two.yaml\nmode: sim\nfaults: {loss: [0, 0.5]}\nseeds: 2\n"));
  ASSERT_TRUE(loaded.ok()) << loaded.error().format();
  const Campaign& c = loaded.value();
  const std::vector<RunConfig> runs = mitl::expand(c);
  std::vector<std::optional<mitl::RunResult>> results(runs.size());
  // Finished in reverse order, one not at all.
  for (std::size_t i = runs.size(); i-- > 1;) {
    mitl::RunResult r;
    r.id = runs[i].id;
    r.config_key = runs[i].config_key;
    r.exit_code = i == 2 ? 70 : 0;
    r.status = i == 2 ? mitl::RunStatus::Failed : mitl::RunStatus::Held;
    if (i != 2) {
      mitl::RunMetrics m;
      m.all_held = true;
      m.verdict = {{"R1", true}, {"R2", true}};
      m.exchange_time = 10.0 + static_cast<double>(i);
      m.dropped = {"R1", "R2"};
      r.metrics = m;
    }
    r.trace = "runs/" + r.id + "/trace.json";
    results[i] = r;
  }
  const std::vector<std::string> cols = mitl::result_columns(c);
  EXPECT_EQ(cols.front(), "run");
  EXPECT_EQ(cols.back(), "trace");
  for (const char* must : {"scenario", "loss", "seed", "status", "exit_code", "all_held", "verdict_R1", "verdict_R2",
                           "collected", "delivered", "accepted", "rejected", "exchange_time", "drops",
                           "detection_latency", "rounds", "wall_s"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), must), cols.end()) << must;

  const std::string csv = mitl::results_csv(c, runs, results);
  std::istringstream lines(csv);
  std::vector<std::string> rows;
  for (std::string l; std::getline(lines, l);) rows.push_back(l);
  ASSERT_EQ(rows.size(), 1u + 3u);  // header + finished runs
  EXPECT_EQ(rows[1].substr(0, runs[1].id.size()), runs[1].id);
  EXPECT_EQ(rows[3].substr(0, runs[3].id.size()), runs[3].id);
  EXPECT_NE(rows[2].find(",failed,70,"), std::string::npos) << rows[2];
  EXPECT_NE(rows[1].find(",R1;R2,"), std::string::npos) << rows[1];

  const nlohmann::json j = nlohmann::json::parse(mitl::results_json(c, runs, results));
  EXPECT_EQ(j["format"], "mitl-experiment/1");
  EXPECT_EQ(j["runs_total"], 4);
  EXPECT_EQ(j["runs_finished"], 3);
  EXPECT_EQ(j["complete"], false);
  EXPECT_EQ(j["columns"].size(), cols.size());
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][0]["run"], runs[1].id);
  EXPECT_EQ(j["runs"][0]["dropped"], nlohmann::json::array({"R1", "R2"}));
  EXPECT_TRUE(j["runs"][1]["all_held"].is_null());
  EXPECT_EQ(j["runs"][2]["exchange_time"], 13.0);

  // Per cell: loss 0 has one finished run (seed 2), loss 0.5 two (one failed).
  const std::vector<mitl::CellSummary> cells = mitl::summarize(c, runs, results);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0].values, std::vector<std::string>{"0"});
  EXPECT_EQ(cells[0].finished, 1u);
  EXPECT_EQ(cells[1].finished, 2u);
  EXPECT_EQ(cells[1].held, 1u);
  EXPECT_EQ(cells[1].failed, 1u);
  const std::string md = mitl::summary_markdown(c, runs, results, {"success.svg"});
  EXPECT_NE(md.find("| loss | runs | held |"), std::string::npos) << md;
  EXPECT_NE(md.find("incomplete"), std::string::npos) << md;
  EXPECT_NE(md.find("![success.svg](success.svg)"), std::string::npos) << md;
}


// ---- network faults (partition, netloss, flap) and the hosts key ------------------------------

TEST(CampaignFaults, NetworkFaultGrammar) {
  const auto p = mitl::parse_fault(FaultKind::Partition, "c@5:4");
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p->host, "c");
  EXPECT_EQ(p->at, 5);
  EXPECT_EQ(p->seconds, 4);
  EXPECT_EQ(p->count, 1);
  EXPECT_TRUE(p->robot.empty());
  EXPECT_EQ(mitl::fault_argument(p.value()), "partition:c@5:4");
  EXPECT_EQ(mitl::partition_windows(p.value()), (std::vector<std::pair<double, double>>{{0, 4}}));

  const auto f = mitl::parse_fault(FaultKind::Flap, "rack-2@10.5:1.5:3");
  ASSERT_TRUE(f.ok()) << f.error();
  EXPECT_EQ(f->host, "rack-2");
  EXPECT_EQ(f->at, 10.5);
  EXPECT_EQ(f->seconds, 1.5);
  EXPECT_EQ(f->count, 3);
  EXPECT_EQ(mitl::partition_windows(f.value()),
            (std::vector<std::pair<double, double>>{{0, 1.5}, {3, 4.5}, {6, 7.5}}));

  const auto n = mitl::parse_fault(FaultKind::NetLoss, "b:0.050");
  ASSERT_TRUE(n.ok()) << n.error();
  EXPECT_EQ(n->host, "b");
  EXPECT_EQ(n->loss, 0.05);
  EXPECT_EQ(n->text, "b:0.05");  // one spelling per value, as for loss
  EXPECT_TRUE(mitl::partition_windows(n.value()).empty());

  for (const auto& [kind, bad, part] : std::vector<std::tuple<FaultKind, std::string, std::string>>{
           {FaultKind::Partition, "c@5", "expected partition HOST@TIME:SECONDS"},
           {FaultKind::Partition, "c@5:0", "positive"},
           {FaultKind::Partition, "c:5:4", "HOST"},
           {FaultKind::Partition, "2c@5:4", "HOST"},
           {FaultKind::Partition, "c@-1:4", "TIME"},
           {FaultKind::Flap, "c@5:4", "COUNT"},
           {FaultKind::Flap, "c@5:4:0", "COUNT"},
           {FaultKind::Flap, "c@5:4:2.5", "COUNT"},
           {FaultKind::NetLoss, "b", "expected netloss HOST:PROBABILITY"},
           {FaultKind::NetLoss, "b:1.5", "between 0 and 1"},
           {FaultKind::NetLoss, "b@1:0.1", "HOST"}}) {
    const auto r = mitl::parse_fault(kind, bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().find(part), std::string::npos) << bad << ": " << r.error();
  }
}

TEST(CampaignFaults, NetworkKindsAreLaunchOnlyAndNeedHosts) {
  for (const FaultKind k : {FaultKind::Partition, FaultKind::NetLoss, FaultKind::Flap}) {
    const mitl::FaultKindInfo& info = mitl::fault_kind_info(k);
    EXPECT_TRUE(info.network) << info.name;
    EXPECT_FALSE(info.targets_process) << info.name;
    EXPECT_TRUE(mitl::mode_supports(mitl::RunMode::Launch, k)) << info.name;
    EXPECT_FALSE(mitl::mode_supports(mitl::RunMode::Sim, k)) << info.name;
    EXPECT_EQ(mitl::find_fault_kind(info.name), &info);
  }
  for (const FaultKind k : {FaultKind::Loss, FaultKind::Kill, FaultKind::Stall, FaultKind::Delay, FaultKind::Restart})
    EXPECT_FALSE(mitl::fault_kind_info(k).network);
  EXPECT_TRUE(mitl::fault_kind_info(FaultKind::Restart).targets_process);
  EXPECT_EQ(mitl::fault_kinds().size(), 8u);
}

TEST(Campaign, NetworkFaultsWithAHostsFile) {
  Campaign c = parse_ok(R"(scenarios: s.yaml
mode: launch
hosts: ../hosts/three_hosts.yaml
faults:
  partition: [none, c@5:4]
  netloss: [b:0.05, [b:0.01, c:0.01]]
  flap: c@5:1:2
seeds: 1
)");
  EXPECT_EQ(c.hosts, "../hosts/three_hosts.yaml");
  EXPECT_EQ(c.hosts_line, 3);
  ASSERT_EQ(c.faults.size(), 3u);
  EXPECT_EQ(c.faults[0].kind, FaultKind::Partition);
  EXPECT_EQ(c.faults[1].values[1].text(), "b:0.01+c:0.01");
  c.scenarios[0].exchange = "paper";  // as load_campaign_file() would fill it in
  const std::vector<RunConfig> runs = mitl::expand(c);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_NE(runs[2].id.find("-partitionc@5_4-"), std::string::npos) << runs[2].id;  // ":" is not file-name safe
  const auto args = mitl::run_arguments(c, runs[3], "OUT");
  for (const char* f : {"partition:c@5:4", "netloss:b:0.01", "netloss:c:0.01", "flap:c@5:1:2"})
    EXPECT_NE(std::find(args.begin(), args.end(), f), args.end()) << f;
}

TEST(Campaign, NetworkFaultAndHostsMistakesNameLineAndKey) {
  struct Case {
    std::string text;
    int line;
    std::string key, part;
  };
  for (const Case& b : std::vector<Case>{
           {"scenarios: s.yaml\nmode: launch\nfaults:\n  partition: c@5:4\nseeds: 1\n", 4, "faults.partition",
            "needs `hosts:`"},
           {"scenarios: s.yaml\nmode: sim\nhosts: h.yaml\nseeds: 1\n", 3, "hosts", "only for mode launch"},
           {"scenarios: s.yaml\nmode: sim\nfaults:\n  netloss: b:0.1\nseeds: 1\n", 4, "faults.netloss", "cannot realise"},
           {"scenarios: s.yaml\nmode: launch\nhosts: h.yaml\nfaults:\n  flap: [c@5:1]\nseeds: 1\n", 5, "faults.flap[0]",
            "expected flap HOST@TIME:SECONDS:COUNT"},
           {"scenarios: s.yaml\nmode: launch\nhosts: ''\nseeds: 1\n", 3, "hosts", "path of a hosts file"}}) {
    auto c = parse_campaign(b.text, "bad.yaml");
    ASSERT_FALSE(c.ok()) << b.text;
    EXPECT_EQ(c.error().line, b.line) << c.error().format();
    EXPECT_EQ(c.error().key, b.key) << c.error().format();
    EXPECT_NE(c.error().message.find(b.part), std::string::npos) << c.error().format();
  }
}

TEST(Campaign, LoadChecksTheHostsFileAgainstScenariosAndFaults) {
  TempDir t;
  fs::create_directories(t.dir / "exp");
  fs::copy_file(kSource + "/deploy/scenarios/paper_case_study.yaml", t.dir / "case.yaml");
  fs::copy_file(kSource + "/deploy/hosts/three_hosts.yaml", t.dir / "hosts.yaml");
  const std::string good = t.write("exp/good.yaml", "scenarios: ../case.yaml\nmode: launch\nhosts: ../hosts.yaml\n"
                                                    "faults:\n  partition: c@5:4\nseeds: 1\n");
  auto c = mitl::load_campaign_file(good);
  ASSERT_TRUE(c.ok()) << c.error().format();
  EXPECT_EQ(c->hosts_path, (t.dir / "hosts.yaml").string());

  const std::string host = t.write("exp/host.yaml", "scenarios: ../case.yaml\nmode: launch\nhosts: ../hosts.yaml\n"
                                                    "faults:\n  partition: [c@5:4, z@5:4]\nseeds: 1\n");
  auto h = mitl::load_campaign_file(host);
  ASSERT_FALSE(h.ok());
  EXPECT_EQ(h.error().line, 5);
  EXPECT_EQ(h.error().key, "faults.partition");
  EXPECT_NE(h.error().message.find("no host named 'z'"), std::string::npos) << h.error().format();

  // A hosts file that does not place every robot of the scenario is an error at the hosts key.
  t.write("short.yaml", "subnet: 10.77.0.0/24\nhosts:\n  a: {processes: [world, R0, R1]}\n");
  const std::string roster =
      t.write("exp/roster.yaml", "scenarios: ../case.yaml\nmode: launch\nseeds: 1\nhosts: ../short.yaml\n");
  auto r = mitl::load_campaign_file(roster);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().line, 4);
  EXPECT_EQ(r.error().key, "hosts");
  EXPECT_NE(r.error().message.find("robot R2"), std::string::npos) << r.error().format();
}

}  // namespace
