#include "mitl/protocol/log.hpp"

#include <iostream>
#include <map>
#include <mutex>
#include <string>

namespace mitl::protocol {
namespace {

std::mutex& sink_mutex() {
  static std::mutex m;
  return m;
}

LogSink& sink() {
  static LogSink s;
  return s;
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
  static std::mutex m;
  static std::map<std::string, std::uint64_t, std::less<>> counts;
  std::uint64_t n = 0;
  {
    std::lock_guard lock(m);
    auto it = counts.find(key);
    if (it == counts.end()) it = counts.emplace(std::string(key), 0).first;
    n = ++it->second;
  }
  if (n <= 10) {
    log_line(line);
  } else if (n % 1000 == 0) {
    log_line(std::string(line) + " (" + std::to_string(n) + " such so far)");
  }
}

}  // namespace mitl::protocol
