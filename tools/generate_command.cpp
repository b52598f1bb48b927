// `mitl generate`: write a seeded scale-study scenario (scenario_generator.hpp) as YAML.
#include <fstream>
#include <iostream>
#include <regex>
#include <string>

#include "command.hpp"
#include "mitl/model/scenario_generator.hpp"

namespace mitl::cli {
namespace {

struct GenerateOptions {
  GeneratorOptions gen;
  std::string region_size = "8x8";
  std::string metric = "euclidean";
  std::string exchange = "paper";
  std::string collab = "meet";
  std::string after = "total";
  std::string style = "family";
  std::string strategy = "partition";
  bool collab_given = false;
  bool strategy_given = false;
  std::string tasks;  ///< "poisson:RATE"
  std::string out = "-";
};

/// "RxC" or "N" (square) into the generator's region sides, or exit 2.
void parse_region_size(const std::string& text, GeneratorOptions& g) {
  static const std::regex form(R"(([0-9]{1,4})(?:x([0-9]{1,4}))?)");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    fail("--region-size: '" + text + "' is not ROWSxCOLS or SIDE (e.g. 8x8 or 8)");
  g.region_rows = std::stoi(m[1].str());
  g.region_cols = m[2].matched ? std::stoi(m[2].str()) : g.region_rows;
  if (g.region_rows < 2 || g.region_cols < 2 || g.region_rows > 1024 || g.region_cols > 1024)
    fail("--region-size: each side must be in 2..1024, got " + text);
}

int run_generate(GenerateOptions o) {
  parse_region_size(o.region_size, o.gen);
  o.gen.metric = o.metric == "chebyshev" ? SensingMetric::Chebyshev : SensingMetric::Euclidean;
  o.gen.exchange = exchange_mode_from(o.exchange).value_or(ExchangeMode::Paper);
  o.gen.collab = o.collab == "task" ? GeneratedCollab::Task : GeneratedCollab::Meet;
  o.gen.bound = o.after == "worst" ? GeneratedBound::WorstCase : GeneratedBound::PaperTotal;
  o.gen.style = o.style == "paper" ? GeneratorStyle::Paper : GeneratorStyle::Family;
  if (o.strategy_given) o.gen.strategy = agile_strategy_from(o.strategy).value_or(AgileStrategy::Partition);
  if (o.gen.style == GeneratorStyle::Paper && o.collab_given)
    fail("--collab: only for --style family (the paper style draws its collaborative terms at random)");
  if (!o.tasks.empty()) {
    static const std::regex form(R"(poisson:([0-9]+(\.[0-9]+)?))");
    std::smatch m;
    if (!std::regex_match(o.tasks, m, form))
      fail("--tasks: '" + o.tasks + "' is not poisson:RATE (tasks per time unit, e.g. poisson:0.05)");
    o.gen.task_rate = std::stod(m[1].str());
    if (!(o.gen.task_rate > 0) || o.gen.task_rate > 100) fail("--tasks: the rate must be in (0, 100], got " + m[1].str());
    if (o.gen.style == GeneratorStyle::Paper) fail("--tasks: only for --style family");
  }
  const Result<GeneratedScenario> g = generate_scenario(o.gen);
  // The generator names the option at fault (without its dashes).
  if (!g) fail("--" + g.error().key + ": " + g.error().message);
  if (o.out == "-") {
    std::cout << g->yaml;
  } else {
    std::ofstream f(o.out, std::ios::binary);
    f << g->yaml;
    if (!f) fail("--out: cannot write " + o.out);
  }
  // The figures go to stderr, so that `mitl generate > s.yaml` leaves a clean file.
  std::cerr << "generated " << o.gen.robots << " heavy robots on a " << g->grid_rows << "x" << g->grid_cols << " grid ("
            << g->regions << " regions"
            << (o.gen.agiles > 1 ? ", " + std::to_string(o.gen.agiles) + " agile robots, " +
                                       std::string(to_string(o.gen.strategy.value_or(AgileStrategy::Partition)))
                                 : std::string())
            << "), ticks_per_unit " << g->ticks_per_unit << ", exchange bound "
            << g->exchange_bound << " ticks, run of " << g->end_tick << " ticks"
            << (o.gen.task_rate > 0 ? ", " + std::to_string(g->tasks) + " online tasks" : std::string())
            << (o.out == "-" ? "" : ": " + o.out) << "\n";
  return 0;
}

}  // namespace

Runner add_generate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate",
      "Write a seeded scale-study scenario: regions in snake order, one heavy robot each, one or more agile robots");
  sub->add_option("--robots", o->gen.robots, "Heavy robots (one per region, regions near-square)")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  sub->add_option("--region-size", o->region_size, "Cells per region, ROWSxCOLS or SIDE")->capture_default_str();
  sub->add_option("--obstacles", o->gen.obstacles, "Fraction of each region's cells blocked, every region kept connected")
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  sub->add_option("--seed", o->gen.seed, "Seed: the same options and seed give the same file")->capture_default_str();
  sub->add_option("--metric", o->metric, "Sensing metric")
      ->check(CLI::IsMember({"euclidean", "chebyshev"}))
      ->capture_default_str();
  sub->add_option("--exchange", o->exchange,
                  "Request exchange: paper (two rounds), eager (round one delivers too) or direct (round two only "
                  "where requests are due)")
      ->check(CLI::IsMember({"paper", "eager", "direct"}))
      ->capture_default_str();
  sub->add_option("--agile", o->gen.agiles,
                  "Agile robots (R0, A1, ...): the route is cut into one chain each, every one starting on its chain")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sub->add_option("--strategy", o->strategy,
                  "How several agile robots share the exchange (agile_strategy, written when --agile > 1 or given)")
      ->check(CLI::IsMember({"partition", "staggered"}))
      ->capture_default_str();
  sub->add_option("--collab", o->collab,
                  "Collaborative term with the next robot: meet (it comes to a cell of this robot's region) or task "
                  "(it visits a cell of its own region)")
      ->check(CLI::IsMember({"meet", "task"}))
      ->capture_default_str();
  sub->add_option("--after", o->after,
                  "Collaborative windows after: total (the paper's t_total) or worst (the implementation's worst case)")
      ->check(CLI::IsMember({"total", "worst"}))
      ->capture_default_str();
  sub->add_option("--style", o->style,
                  "Missions: family (the scale family) or paper (random missions in the case study's style, no "
                  "obstacles: the timing study of the paper's Fig. 6)")
      ->check(CLI::IsMember({"family", "paper"}))
      ->capture_default_str();
  sub->add_option("--name", o->gen.name,
                  "Scenario name (default generated-<robots>-s<seed>, paper style paper-<robots>-<size>-s<seed>)");
  sub->add_option("--tasks", o->tasks,
                  "Online tasks: poisson:RATE adds tasks arriving at RATE per time unit (own F terms, and collab F "
                  "terms after the delivery-latency bound), with a horizon");
  sub->add_option("--out", o->out, "Output YAML file, - for stdout")->capture_default_str();
  return [o, sub] {
    o->collab_given = sub->count("--collab") > 0;
    o->strategy_given = sub->count("--strategy") > 0;
    return run_generate(*o);
  };
}

}  // namespace mitl::cli
