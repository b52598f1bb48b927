// `mitl`: command-line front end. main() only wires subcommands; each lives in its own file.
#include <iostream>
#include <map>

#include "command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mitl-coord: decentralized multi-robot planning under MITL"};
  app.require_subcommand(1);
  std::map<CLI::App*, mitl::cli::Runner> runners;
  auto add = [&](mitl::cli::Runner (*reg)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    mitl::cli::Runner r = reg(app);
    runners[app.get_subcommands({}).at(before)] = std::move(r);
  };
  add(&mitl::cli::add_check);
  add(&mitl::cli::add_plan);
  add(&mitl::cli::add_decompose);
  add(&mitl::cli::add_sim);
  add(&mitl::cli::add_launch);
  add(&mitl::cli::add_render);
  add(&mitl::cli::add_trace);
  add(&mitl::cli::add_replay);
  add(&mitl::cli::add_generate);
  add(&mitl::cli::add_experiment);
  add(&mitl::cli::add_planning_run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "mitl: " << e.what() << "\n" << "Run with --help for usage.\n";
    return mitl::cli::kBadInput;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const mitl::cli::Exit& e) {
    if (!e.message.empty()) std::cerr << e.message << "\n";
    return e.code;
  } catch (const std::exception& e) {
    // Reaching this is a bug in mitl, not bad input; say so plainly.
    std::cerr << "mitl: internal error: " << e.what() << "\n";
    return 70;
  }
  return mitl::cli::kBadInput;
}
