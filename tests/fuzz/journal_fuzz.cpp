// libFuzzer target: the journal reader (read_mcap(), read_journal_bytes()) on arbitrary bytes
// never crashes, hangs or throws; a failure always names what is wrong; a journal that reads
// gives a trace that read_trace() reads (the reader checks what the trace format requires).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "mitl/journal/journal_reader.hpp"
#include "mitl/journal/mcap_reader.hpp"
#include "mitl/trace/trace_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto m = mitl::mcap::read_mcap(bytes, "fuzz.mcap");
  if (!m.ok() && m.error().message.empty()) std::abort();
  const auto j = mitl::read_journal_bytes(bytes, "fuzz.mcap");
  if (!j.ok()) {
    if (j.error().message.empty()) std::abort();
    return 0;
  }
  if (!mitl::read_trace(mitl::journal_trace(j.value())).ok()) std::abort();
  return 0;
}
