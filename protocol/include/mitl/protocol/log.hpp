#pragma once
/// \file log.hpp
/// The transport's few log lines (rejected wire data, drops, lost peers). Core never logs; the
/// transport must, because a rejected sample has no caller to return an error to.
#include <functional>
#include <string_view>

namespace mitl::protocol {

/// Receives one line, without trailing newline. Called from DDS listener threads: must be
/// thread safe and must not block.
using LogSink = std::function<void(std::string_view line)>;

/// Replaces the sink (process wide). An empty function restores the default, which writes
/// "[mitl-transport] <line>" to stderr.
void set_log_sink(LogSink sink);

/// Sends `line` to the current sink.
void log_line(std::string_view line);

/// Sends `line` for the first 10 occurrences of `key` in this process, then for every 1000th
/// (with the count appended): a rogue participant flooding a topic with garbage must not turn
/// the log into the bottleneck, yet every kind of rejection shows up. Thread safe.
void log_limited(std::string_view key, std::string_view line);

}  // namespace mitl::protocol
