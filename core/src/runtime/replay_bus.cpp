#include "mitl/runtime/replay_bus.hpp"

#include <optional>

#include "mitl/base/error.hpp"

namespace mitl {
namespace {

std::string names(const std::map<std::string, Observation>& obs) {
  std::string s;
  for (const auto& [n, o] : obs) s += (s.empty() ? "" : " ") + n;
  return s.empty() ? "nobody" : s;
}

}  // namespace

ReplayBus::ReplayBus(std::vector<ReplayRound> rounds, AgentBus& live, Agents agents)
    : rounds_(std::move(rounds)), live_(live), agents_(agents) {}

std::map<std::string, Decision> ReplayBus::round(Tick tick, const std::map<std::string, Observation>& observations) {
  if (!replaying()) return live_.round(tick, observations);
  const ReplayRound& j = rounds_[next_];
  if (j.tick != tick)
    throw InvalidState("resume: the run asks a round at tick " + std::to_string(tick) + " where the journal's next is at tick " +
                       std::to_string(j.tick) + ": it is not this run's journal");
  if (j.observations != observations) {
    std::string which;
    for (const auto& [n, o] : observations) {
      auto it = j.observations.find(n);
      if (it == j.observations.end() || it->second != o) {
        which = n;
        break;
      }
    }
    throw InvalidState("resume: the round of tick " + std::to_string(tick) + " asks " + names(observations) +
                       " where the journal asked " + names(j.observations) +
                       (which.empty() ? std::string() : "; " + which + "'s observation differs") +
                       ": it is not this run's journal");
  }
  if (agents_ == Agents::CatchUp) {
    const std::map<std::string, Decision> got = live_.round(tick, observations);
    for (const auto& [n, d] : j.decisions) {
      auto it = got.find(n);
      if (it == got.end() || it->second != d)
        throw InvalidState("resume: at tick " + std::to_string(tick) + " " + n +
                           "'s agent decided otherwise than the journal records: it is not this run's agent");
    }
  }
  if (agents_ == Agents::Skip) live_.replayed(tick, observations, j.decisions);
  ++next_;
  return j.decisions;
}

void ReplayBus::drive(Round first, const Advance& advance) {
  std::optional<Round> next = std::move(first);
  while (next && replaying()) next = advance(round(next->tick, next->observations));
  if (next) live_.drive(std::move(*next), advance);
}

std::vector<std::string> ReplayBus::due(Tick tick) {
  if (!replaying()) return live_.due(tick);
  std::vector<std::string> out;
  if (rounds_[next_].tick == tick)
    for (const auto& [n, o] : rounds_[next_].observations) out.push_back(n);
  return out;
}

}  // namespace mitl
