#include "mitl/transport/log.hpp"

#include <iostream>
#include <mutex>
#include <string>

namespace mitl::transport {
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

}  // namespace mitl::transport
