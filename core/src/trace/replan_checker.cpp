#include "replan_checker.hpp"

#include <algorithm>
#include <set>
#include <utility>

namespace mitl::trace_detail {

void ReplanChecker::check_outcomes(const TraceEvent& e, std::size_t index) {
  const std::string label = "replan (events[" + std::to_string(index) + "])";
  if (e.outcomes.size() != e.requests.size()) {
    out_.at(e.tick, e.robot, label + " has " + std::to_string(e.outcomes.size()) + " outcome(s) for " +
                                 std::to_string(e.requests.size()) + " request(s)");
    return;
  }
  ReplanSeen seen{index, e.tick, e.robot, e.requests, {}};
  for (std::size_t q = 0; q < e.outcomes.size(); ++q) {
    const RequestOutcome& o = e.outcomes[q];
    const std::string at = label + " outcomes[" + std::to_string(q) + "]";
    seen.accepted.push_back(o.accepted);
    // The reader has required a reason of every rejected outcome, so None here was written.
    if (o.accepted && o.reason != RejectReason::None) {
      out_.at(e.tick, e.robot, at + ": accepted, but with reason '" + to_string(o.reason) + "'");
    } else if (!o.accepted && o.reason == RejectReason::None) {
      out_.at(e.tick, e.robot, at + ": rejected, but with reason 'accepted'");
    }
  }
  const bool any = std::find(seen.accepted.begin(), seen.accepted.end(), true) != seen.accepted.end();
  if (e.ok && !any) out_.at(e.tick, e.robot, label + " says accepted (switched to a new run), but no outcome is accepted");
  if (!e.ok && any) out_.at(e.tick, e.robot, label + " says not accepted, but some outcome is accepted");
  replans_.push_back(std::move(seen));
}

void ReplanChecker::remember_message(const TraceEvent& e, std::size_t index) {
  if (e.type == EventKind::Deliver) {
    // Retries repeat (sender, seq) with the same requests; the first one stands for all.
    deliveries_.try_emplace({e.from, e.to, e.seq}, Delivery{e.tick, e.requests});
  } else if (e.type == EventKind::Ack) {
    acks_.push_back(AckSeen{index, e.tick, e.from, e.to, e.ack_seq, e.accepted});
  }
}

/// A replan is reported in the decision whose outbox carries the ack of that delivery, and the
/// world stamps outbox messages with the tick they are sent at, one later than the decision's:
/// the ack of a replan at tick t is an ack event from the robot at tick t + 1 whose ack_seq names
/// a delivery to it (at or before t) of the same requests. A delivery answered again (a
/// duplicate) repeats its first ack, so each delivery pairs once, with the first replan that
/// matches; a replan whose ack was lost or not recorded is not cross-checked.
void ReplanChecker::check_against_acks() {
  // Indexed by (sender, tick) so that a long trace full of retried acks stays linear.
  std::map<std::pair<std::string, Tick>, std::vector<std::size_t>> by_sender;
  for (std::size_t k = 0; k < acks_.size(); ++k) by_sender[{acks_[k].from, acks_[k].tick}].push_back(k);
  std::set<std::tuple<std::string, std::string, std::uint32_t>> paired;  // deliveries
  std::set<std::size_t> used;                                           // acks_ indices
  for (const ReplanSeen& rp : replans_) {
    auto candidates = by_sender.find({rp.robot, rp.tick + 1});
    if (candidates == by_sender.end()) continue;
    for (std::size_t k : candidates->second) {
      const AckSeen& a = acks_[k];
      if (used.count(k)) continue;
      const std::tuple<std::string, std::string, std::uint32_t> key{a.to, a.from, a.ack_seq};
      auto d = deliveries_.find(key);
      if (d == deliveries_.end() || d->second.tick > rp.tick || d->second.requests != rp.requests || paired.count(key))
        continue;
      used.insert(k);
      paired.insert(key);
      const std::string ack = "its ack (events[" + std::to_string(a.index) + "], " + a.from + " -> " + a.to +
                              " at tick " + std::to_string(a.tick) + ", ack_seq " + std::to_string(a.ack_seq) + ")";
      const std::string label = "replan (events[" + std::to_string(rp.index) + "])";
      if (a.accepted.size() != rp.accepted.size()) {
        out_.at(rp.tick, rp.robot,
                label + " has " + std::to_string(rp.accepted.size()) + " outcome(s), " + ack + " " +
                    std::to_string(a.accepted.size()) + " accepted flag(s)");
        break;
      }
      for (std::size_t q = 0; q < rp.accepted.size(); ++q)
        if (a.accepted[q] != rp.accepted[q])
          out_.at(rp.tick, rp.robot,
                  label + " outcomes[" + std::to_string(q) + "] '" + rp.requests[q] + "' is " +
                      (rp.accepted[q] ? "accepted" : "rejected") + ", " + ack + " says " +
                      (a.accepted[q] ? "accepted" : "rejected"));
      break;
    }
  }
}

}  // namespace mitl::trace_detail
