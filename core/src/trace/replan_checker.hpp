#pragma once
// The part of check_trace() about replans (docs/trace.md, "Outcomes"): each replan's outcomes
// against its requests and its own "accepted", and against the robot's ack of that delivery.
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "mitl/trace/recording.hpp"
#include "trace_problems.hpp"

namespace mitl::trace_detail {

/// Collects the replans, deliveries and acks of a trace (in event order) and checks them.
class ReplanChecker {
 public:
  explicit ReplanChecker(Problems& out) : out_(out) {}

  /// One outcome per request, each "accepted" exactly when its reason is (RejectReason::None),
  /// and the event's "accepted" (switched to a new run) true exactly when some outcome is. The
  /// reader has checked each outcome's shape and request text. A consistent replan is kept for
  /// check_against_acks().
  void check_outcomes(const TraceEvent& replan, std::size_t index);
  /// Keeps a deliver or ack event (index in "events") for check_against_acks().
  void remember_message(const TraceEvent& e, std::size_t index);
  /// Pairs each kept replan with the robot's ack of that delivery and compares their flags.
  void check_against_acks();

 private:
  /// A deliver event's tick and requests, keyed by (from, to, seq).
  struct Delivery {
    Tick tick = 0;
    std::vector<std::string> requests;
  };
  struct AckSeen {
    std::size_t index = 0;  ///< in "events"
    Tick tick = 0;
    std::string from, to;
    std::uint32_t ack_seq = 0;
    std::vector<bool> accepted;
  };
  /// A replan whose outcomes were consistent on their own.
  struct ReplanSeen {
    std::size_t index = 0;  ///< in "events"
    Tick tick = 0;
    std::string robot;
    std::vector<std::string> requests;
    std::vector<bool> accepted;  ///< per outcome
  };

  Problems& out_;
  std::map<std::tuple<std::string, std::string, std::uint32_t>, Delivery> deliveries_;
  std::vector<AckSeen> acks_;
  std::vector<ReplanSeen> replans_;
};

}  // namespace mitl::trace_detail
