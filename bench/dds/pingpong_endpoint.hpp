#pragma once
/// \file pingpong_endpoint.hpp
/// One side of dds_pingpong, whichever DDS implementation it runs on: a writer of Ping samples
/// on one topic and a reader on the other. The vendor's listener reports what arrived
/// (received()) and how many writers the reader is matched with (writers_matched()); waiting
/// for an echo and for the end of the run is the same for every vendor.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

namespace mitl::bench {

/// The sequence number with which ping tells pong to stop; pong does not echo it.
inline constexpr std::uint32_t kPingStop = 0xFFFFFFFFu;

class PingEndpoint {
 public:
  PingEndpoint() = default;
  virtual ~PingEndpoint() = default;
  PingEndpoint(const PingEndpoint&) = delete;
  PingEndpoint& operator=(const PingEndpoint&) = delete;

  /// Writes one Ping sample.
  virtual void send(std::uint32_t seq, const std::vector<std::uint8_t>& payload) = 0;

  /// Waits until a sample with `seq` arrived; false on timeout.
  bool wait_for(std::uint32_t seq, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return last_seq_ == seq; });
  }

  /// Pong: waits until ping says stop or its writer goes away.
  void serve() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return last_seq_ == kPingStop || (peer_seen_ && peer_writers_ == 0); });
  }

 protected:
  /// A sample `seq` arrived (called from the vendor's listener thread).
  void received(std::uint32_t seq) {
    std::lock_guard lock(mutex_);
    last_seq_ = seq;
    cv_.notify_all();
  }
  /// The reader is now matched with `current` writers.
  void writers_matched(int current) {
    std::lock_guard lock(mutex_);
    peer_writers_ = current;
    if (current > 0) peer_seen_ = true;
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint32_t last_seq_ = 0;
  int peer_writers_ = 0;
  bool peer_seen_ = false;
};

}  // namespace mitl::bench
