#include "trace_reader.hpp"

#include <fstream>
#include <sstream>

#include "command.hpp"
#include "mitl/trace/trace_reader.hpp"

namespace mitl::cli {

Recording read_recording(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path + ": cannot read the trace");
  std::stringstream text;
  text << f.rdbuf();
  if (!f) fail(path + ": cannot read the trace");
  auto trace = read_trace(text.str());
  if (!trace) {
    const std::vector<Diagnostic>& all = trace.error().diagnostics;
    const std::string more = all.size() > 1 ? " (and " + std::to_string(all.size() - 1) + " more problems)" : "";
    fail(path + ": " + all.front().format() + more);
  }
  return std::move(trace.value().recording);
}

}  // namespace mitl::cli
