/// \file rogue_main.cpp
/// mitl-rogue: a hostile DDS participant for the robustness tests. It joins a run's domain and,
/// until --duration-ms has passed (or SIGTERM/SIGINT), writes a rotating mix of bad samples on
/// every robot's mitl/dec/<R>, mitl/status/<R>, mitl/obs/<R> and on mitl/control: unknown and
/// foreign robot ids, cells off the grid, absurd ticks, wrong and (once sniffed) real run ids
/// with invalid content, invalid enum values, over-long sequences and strings, a 10 MB formula,
/// impossible pids, and malformed payloads under the real type names (rogue/malformed.hpp).
/// A correct run must not change at all. Prints one summary line on stdout at the end.
/// Exit codes: 0 done, 2 bad arguments or scenario, 70 the middleware refused.
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "mitl/base/error.hpp"
#include "mitl/model/scenario.hpp"
#include "rogue/flood.hpp"
#include "rogue/replay.hpp"
#include "rogue/rogue.hpp"
#include "rogue/selection.hpp"

namespace {

std::atomic<bool> g_stop{false};  // lock-free, hence async-signal-safe

extern "C" void on_signal(int) { g_stop.store(true); }

/// Runs `body` and maps what it throws to the exit codes of the file comment (0 when it returns).
template <class Body>
int guarded(Body body) {
  try {
    body();
    return 0;
  } catch (const mitl::InvalidArgument& e) {
    std::cerr << "mitl-rogue: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mitl-rogue: " << e.what() << "\n";
    return 70;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mitl-rogue: writes garbage on every topic of a mitl-coord run (robustness tests)"};
  std::string scenario_path;
  mitl::rogue::RogueOptions options;
  int duration_ms = 5000, period_ms = 5, huge_every_ms = 1000;
  app.add_option("--scenario", scenario_path, "Scenario YAML file (robot names, grid)")->required();
  // Required: a rogue that defaulted to domain 0 would attack whatever runs there.
  app.add_option("--domain", options.dds.domain_id, "DDS domain id")->required()->check(CLI::Range(0, 232));
  app.add_option("--profile", options.dds.profile_file, "Fast DDS XML profile (as given to the run)");
  app.add_option("--duration-ms", duration_ms, "How long to keep publishing")->check(CLI::Range(1, 3600000));
  app.add_option("--seed", options.seed, "Seed of the random choices");
  app.add_option("--period-ms", period_ms, "One write on every topic per period")->check(CLI::Range(1, 60000));
  app.add_option("--huge-every-ms", huge_every_ms, "Period of the 10 MB formula samples")
      ->check(CLI::Range(1, 3600000));
  app.add_option("--huge-depth", options.huge_depth, "History depth of the writers of those samples")
      ->check(CLI::Range(1, 32));
  std::string huge_on = "both";
  app.add_option("--huge-on", huge_on, "Topics of those samples: dec, obs or both")
      ->check(CLI::IsMember({"dec", "obs", "both"}));
  app.add_option("--only", options.only, "Write only these categories (or prefixes, e.g. raw), repeatable")
      ->delimiter(',');
  std::string flood_target, flood_vendor = "fastdds";
  mitl::rogue::FloodOptions flood;
  int flood_wait_ms = 20000;
  app.add_option("--flood", flood_target,
                 "Flood one topic instead: dec/R, obs/R, status/R or control (valid-looking samples, full speed)");
  app.add_option("--flood-count", flood.count, "Samples the flood writes")->check(CLI::Range(1, 100000000));
  app.add_option("--flood-bytes", flood.bytes, "Formula length of each flooded decision/observation")
      ->check(CLI::Range(1, 64 << 20));
  app.add_option("--flood-vendor", flood_vendor, "Who writes the flood")->check(CLI::IsMember({"fastdds", "cyclone"}));
  app.add_option("--flood-wait-ms", flood_wait_ms, "Wait this long for the world's first observation")
      ->check(CLI::Range(0, 3600000));
  std::string record_file, replay_file;
  app.add_option("--record", record_file, "Record one run's claims and world observations into FILE (see --replay)");
  app.add_option("--replay", replay_file, "Replay FILE's claims and observations from their recorded GUID prefixes")
      ->excludes("--record");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "mitl-rogue: " << e.what() << "\n";
    return 2;
  }
  if (auto bad = mitl::rogue::unknown_selector(options.only)) {
    std::cerr << "mitl-rogue: --only " << *bad << ": no such category (see rogue/category.hpp)\n";
    return 2;
  }
  auto sc = mitl::load_scenario_file(scenario_path);
  if (!sc) {
    std::cerr << sc.error().format() << "\n";
    return 2;
  }
  for (const auto& r : sc->robots) options.roster.push_back(r.name);
  options.grid = {sc->grid.rows(), sc->grid.cols()};
  // Announce every 50 ms, not the run's 500: a run's processes start after the rogue, and on an
  // idle machine a whole case study (400 ms over Cyclone) could be over before they learnt of
  // it from a periodic announcement.
  options.dds.announcement = std::chrono::milliseconds(50);
  options.duration = std::chrono::milliseconds(duration_ms);
  options.period = std::chrono::milliseconds(period_ms);
  options.huge_every = std::chrono::milliseconds(huge_every_ms);
  options.huge_decisions = huge_on != "obs";
  options.huge_observations = huge_on != "dec";

  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  if (!record_file.empty() || !replay_file.empty()) {
    mitl::rogue::ReplayOptions replay{options.dds, options.roster, record_file.empty() ? replay_file : record_file,
                                      std::chrono::milliseconds(duration_ms)};
    return guarded([&] {
      if (record_file.empty()) {
        (void)mitl::rogue::replay_run(replay, g_stop);  // prints its own summary (replay.cpp)
      } else {
        std::cout << mitl::rogue::record_run(replay, g_stop) << std::endl;
      }
    });
  }
  if (!flood_target.empty()) {
    auto target = mitl::rogue::parse_flood_target(flood_target, options.roster);
    if (!target) {
      std::cerr << "mitl-rogue: --flood " << flood_target << ": no such topic in " << scenario_path << "\n";
      return 2;
    }
    flood.dds = options.dds;
    flood.roster = options.roster;
    flood.grid = options.grid;
    flood.target = *target;
    flood.cyclone = flood_vendor == "cyclone";
    flood.wait = std::chrono::milliseconds(flood_wait_ms);
    return guarded([&] {
      const auto report = flood.cyclone ? mitl::rogue::flood_cyclone(flood, g_stop) : mitl::rogue::flood_fastdds(flood, g_stop);
      std::cout << mitl::rogue::summary(flood, report) << std::endl;
    });
  }
  return guarded([&] {
    mitl::rogue::Rogue rogue(options);
    std::cerr << "mitl-rogue: on domain " << options.dds.domain_id << ", " << options.roster.size()
              << " robots, for " << duration_ms << " ms\n";
    // The summary before the participants are deleted: if Fast DDS ever holds the exit (a
    // test then diagnoses the hang from the stacks), what was written is still on record.
    std::cout << mitl::rogue::summary(rogue.run(g_stop)) << std::endl;
  });  // ~Rogue deletes every entity; exit code 0 says that went through
}
