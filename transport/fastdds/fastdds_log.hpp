#pragma once
/// \file fastdds_log.hpp
/// Fast DDS's own log lines through ours (protocol/log.hpp): rate-limited per category and
/// function like every other rejection. Fast DDS logs (unlimited, on stdout) some refusals we
/// rely on, e.g. a sample over a reader's preallocated size (ReaderHistory::
/// can_change_be_added_nts); a flood of 5,000 of them was 5,000 lines on the world's log.
namespace mitl::transport::detail {

/// Replaces Fast DDS's log consumers by one that forwards to protocol::log_limited(). Once per
/// process; idempotent.
void route_fastdds_log();

}  // namespace mitl::transport::detail
