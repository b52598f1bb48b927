// `mitl`: command-line front end. main() only wires subcommands; each lives in its own file.
#include <algorithm>
#include <iostream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "command.hpp"

namespace {

/// Levenshtein distance, for "did you mean" (names are short).
std::size_t distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The closest of `names` to `word`, if close enough to be a typo of it (a third of its length).
std::string nearest(std::string_view word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& n : names) {
    const std::size_t d = distance(word, n);
    if (d < best_d) best = n, best_d = d;
  }
  return best;
}

/// What was misspelt on the command line, with a suggestion; empty when nothing was. Checked
/// before CLI11 parses, which would say "A subcommand is required" for `mitl chek` and "The
/// following arguments were not expected" for a misspelt flag.
std::string misspelt(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return {};
  const std::string first = argv[1];
  if (first.empty() || first[0] == '-') return {};
  CLI::App* sub = nullptr;
  std::vector<std::string> subs;
  for (CLI::App* s : app.get_subcommands({})) {
    subs.push_back(s->get_name());
    if (s->get_name() == first) sub = s;
  }
  if (!sub) {
    const std::string n = nearest(first, subs);
    return "mitl: unknown subcommand '" + first + "'" + (n.empty() ? "" : " (did you mean '" + n + "'?)");
  }
  if (sub->get_prefix_command()) return {};  // its arguments are another program's
  std::vector<std::string> flags;
  for (const CLI::Option* o : sub->get_options())
    for (const std::string& l : o->get_lnames()) flags.push_back("--" + l);
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--") break;
    if (a.rfind("--", 0) != 0) continue;
    a = a.substr(0, a.find('='));
    if (std::find(flags.begin(), flags.end(), a) != flags.end()) continue;
    const std::string n = nearest(a, flags);
    return "mitl " + first + ": unknown flag " + a + (n.empty() ? "" : " (did you mean " + n + "?)");
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mitl-coord: decentralized multi-robot planning under MITL"};
  app.require_subcommand(1);
  // Every option's default in --help (subcommands inherit these option defaults).
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", std::string("mitl-coord ") + MITL_VERSION);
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
  add(&mitl::cli::add_task);
  add(&mitl::cli::add_planning_run);
  if (const std::string bad = misspelt(app, argc, argv); !bad.empty()) {
    std::cerr << bad << "\n" << "Run with --help for usage.\n";
    return mitl::cli::kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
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
