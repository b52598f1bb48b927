// The vendor-neutral half of the flood: target names and the summary line.
#include "flood.hpp"

#include <sstream>

namespace mitl::rogue {

std::optional<FloodTarget> parse_flood_target(const std::string& text, const std::vector<std::string>& roster) {
  if (text == "control") return FloodTarget{FloodTarget::Kind::Control, 0};
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const std::string kind = text.substr(0, slash), robot = text.substr(slash + 1);
  FloodTarget t;
  if (kind == "dec") {
    t.kind = FloodTarget::Kind::Decision;
  } else if (kind == "obs") {
    t.kind = FloodTarget::Kind::Observation;
  } else if (kind == "status") {
    t.kind = FloodTarget::Kind::Status;
  } else {
    return std::nullopt;
  }
  for (std::size_t i = 0; i < roster.size(); ++i) {
    if (roster[i] == robot) {
      t.robot = static_cast<std::uint16_t>(i);
      return t;
    }
  }
  return std::nullopt;
}

std::string summary(const FloodOptions& options, const FloodReport& report) {
  std::ostringstream s;
  s << "mitl-rogue: flood with " << (options.cyclone ? "cyclone" : "fastdds") << ": wrote " << report.written
    << " samples of " << options.bytes << " B, refused " << report.refused << ", in " << report.elapsed.count()
    << " ms, " << (report.run_seen ? "after the world was heard" : "without hearing the world");
  return s.str();
}

}  // namespace mitl::rogue
