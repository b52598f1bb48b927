// `mitl replay TRACE --out page.html`: one self-contained HTML page that plays a trace back
// (replay_page.hpp). Like `mitl render` it needs only the trace: read_trace() rebuilds the
// scenario, and bad input ends with exit 2 and a diagnostic naming the file and the key.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "command.hpp"
#include "mitl/trace/trace_reader.hpp"
#include "replay_page.hpp"

namespace mitl::cli {
namespace {

struct ReplayOptions {
  std::string trace;
  std::string out;
};

int bad_input(const std::string& message) {
  std::cerr << message << "\n";
  return kBadInput;
}

int bad_input(Diagnostic d, const std::string& file) {
  d.file = file;
  return bad_input(d.format());
}

int run_replay(const ReplayOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(o.trace, ec))
    return bad_input(o.trace + ": cannot read the trace: " + (fs::exists(o.trace, ec) ? "not a regular file" : "no such file"));
  std::ifstream in(o.trace, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) return bad_input(o.trace + ": cannot read the trace");
  auto read = read_trace(text.str());
  if (!read) return bad_input(read.error().diagnostics.front(), o.trace);
  auto page = replay_page(read.value());
  if (!page) return bad_input(page.error(), o.trace);

  // Written next to the target and renamed over it, so a failed write leaves no partial page.
  const fs::path out(o.out);
  if (fs::is_directory(out, ec)) return bad_input("--out: " + o.out + " is a directory; give the page's file name");
  const fs::path tmp = out.string() + ".part";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return bad_input("--out: cannot write " + o.out + ": " + std::strerror(errno));
    f << page.value();
    f.close();
    if (!f) {
      fs::remove(tmp, ec);
      return bad_input("--out: cannot write " + o.out);
    }
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    return bad_input("--out: cannot write " + o.out + ": " + why);
  }
  std::cout << out.string() << "\n";
  return 0;
}

}  // namespace

Runner add_replay(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Write a self-contained HTML page that plays a trace back (robots, links, messages, mission terms)");
  sub->add_option("trace", o->trace, "Trace JSON written by `mitl sim` or mitl-world")->required();
  sub->add_option("--out", o->out, "The HTML file to write (its directory must exist)")->required();
  return [o] { return run_replay(*o); };
}

}  // namespace mitl::cli
