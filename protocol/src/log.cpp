#include "mitl/protocol/log.hpp"

#include <iostream>
#include <map>
#include <mutex>
#include <string>

namespace mitl::protocol {
namespace {

// Never destroyed: middleware threads (Fast DDS's log thread, draining its queue while its
// singleton is torn down) may still log during static destruction at exit.
std::mutex& sink_mutex() {
  static auto* m = new std::mutex();
  return *m;
}

LogSink& sink() {
  static auto* s = new LogSink();
  return *s;
}

}  // namespace

void set_log_sink(LogSink s) {
  std::lock_guard lock(sink_mutex());
  sink() = std::move(s);
}

void log_line(std::string_view line) {
  std::lock_guard lock(sink_mutex());
  if (sink()) {
    sink()(line);
    return;
  }
  // One write per line so that lines from several listener threads do not interleave.
  std::string out = "[mitl-transport] ";
  out.append(line);
  out.push_back('\n');
  std::cerr << out << std::flush;
}

void log_limited(std::string_view key, std::string_view line) {
  // Never destroyed, as the sink above.
  static auto* m = new std::mutex();
  static auto* counts = new std::map<std::string, std::uint64_t, std::less<>>();
  std::uint64_t n = 0;
  {
    std::lock_guard lock(*m);
    auto it = counts->find(key);
    if (it == counts->end()) it = counts->emplace(std::string(key), 0).first;
    n = ++it->second;
  }
  if (n <= 10) {
    log_line(line);
  } else if (n % 1000 == 0) {
    log_line(std::string(line) + " (" + std::to_string(n) + " such so far)");
  }
}

}  // namespace mitl::protocol
