// `mitl trace`: the trace of a run rebuilt from its journal (DIR/run.mcap), complete or cut off.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "command.hpp"
#include "mitl/journal/journal_reader.hpp"
#include "mitl/trace/trace.hpp"

namespace mitl::cli {
namespace {

struct TraceOptions {
  std::string input;
  std::string out;
  bool check = false;
};

int run_trace(const TraceOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // A directory stands for its run.mcap, so `mitl trace DIR` works on an --out directory.
  const fs::path journal = fs::is_directory(o.input, ec) ? fs::path(o.input) / "run.mcap" : fs::path(o.input);
  if (!fs::exists(journal, ec)) fail(o.input + ": no journal " + journal.string());
  auto read = read_journal(journal.string());
  if (!read) fail(read.error());
  const Journal& j = read.value();
  const std::string text = journal_trace(j);
  const fs::path out = o.out.empty() ? journal.parent_path() / "trace.json" : fs::path(o.out);
  if (o.out.empty() && j.complete && fs::exists(out, ec)) {
    // The run wrote its own trace: rebuilding it changes nothing, so do not touch the file.
    std::cout << "journal: complete, " << j.ticks << " ticks, " << j.rounds.size() << " rounds; " << out.string()
              << " already holds the run's trace\n";
  } else {
    std::ofstream f(out, std::ios::binary);
    f << text;
    if (!f) fail("--out: cannot write " + out.string());
    std::cout << "journal: " << (j.complete ? "complete" : "truncated (" + j.truncation + ")") << ", " << j.ticks
              << " ticks (last tick " << j.ticks - 1 << "), " << j.rounds.size() << " rounds\n"
              << "trace: " << out.string() << "\n";
  }
  int undecided = 0, violated = 0;
  for (const auto& [robot, v] : j.recording.verdict) {
    undecided += v.undecided ? 1 : 0;
    violated += !v.undecided && !v.satisfied ? 1 : 0;
    std::cout << robot << ": " << (v.undecided ? "undecided" : v.satisfied ? "satisfied" : "violated") << "\n";
  }
  if (o.check) {
    const TraceProblems problems = check_trace(text);
    for (const std::string& p : problems.problems) std::cerr << "check: " << p << "\n";
    if (!problems.problems.empty()) return 1;
    std::cout << "check: the trace obeys every rule of docs/trace.md\n";
  }
  (void)undecided;
  return violated == 0 ? 0 : 1;
}

}  // namespace

Runner add_trace(CLI::App& app) {
  auto o = std::make_shared<TraceOptions>();
  CLI::App* sub = app.add_subcommand("trace", "Rebuild a run's trace from its journal (DIR or DIR/run.mcap), complete or cut off");
  sub->add_option("journal", o->input, "A run's --out directory or its run.mcap")->required();
  sub->add_option("--out", o->out, "Where to write the trace (default: trace.json beside the journal)");
  sub->add_flag("--check", o->check, "Also check the rebuilt trace with check_trace() (exit 1 on a problem)");
  return [o] { return run_trace(*o); };
}

}  // namespace mitl::cli
