#include <sstream>

#include "rogue.hpp"

namespace mitl::rogue {

std::string summary(const RogueReport& r) {
  std::ostringstream s;
  s << "mitl-rogue: wrote " << r.total() << " samples in " << r.elapsed.count() << " ms (decisions " << r.decisions
    << ", statuses " << r.statuses << ", observations " << r.observations << ", controls " << r.controls << "; "
    << r.with_real_run << " with the sniffed run id, " << r.reactive << " in reaction to the run, " << r.refused
    << " refused by the writer):";
  for (std::size_t i = 0; i < kCategories; ++i) s << " " << kCategoryNames[i] << "=" << r.by_category[i];
  s << "; run id " << (r.run ? std::to_string(*r.run) : std::string("not sniffed")) << ", last tick " << r.last_tick;
  return s.str();
}

}  // namespace mitl::rogue
