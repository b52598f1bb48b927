// libFuzzer target: read_trace() and check_trace() on arbitrary text never crash, hang or
// throw; every failure carries at least one diagnostic; a trace that reads is written back by
// write_trace() to a fixpoint (read, write, read again: the same Recording and the same text).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "mitl/trace/trace.hpp"
#include "mitl/trace/trace_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = mitl::read_trace(text);
  (void)mitl::check_trace(std::string(text));
  if (r.ok()) {
    const std::string once = mitl::write_trace(r->scenario, r->recording, r->run);
    const auto again = mitl::read_trace(once);
    if (!again.ok()) std::abort();
    if (!(again->recording == r->recording)) std::abort();
    if (mitl::write_trace(again->scenario, again->recording, again->run) != once) std::abort();
  } else if (r.error().diagnostics.empty()) {
    std::abort();
  }
  return 0;
}
