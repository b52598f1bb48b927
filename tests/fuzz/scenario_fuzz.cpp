// libFuzzer target: load_scenario must turn any byte string into a Scenario or a Diagnostic,
// never crash, hang or leak. Every diagnostic must point at a line of the input.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mitl/model/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const mitl::Result<mitl::Scenario> r = mitl::load_scenario(text, "fuzz.yaml");
  if (!r.ok()) {
    if (r.error().line <= 0 || r.error().message.empty()) std::abort();
    (void)r.error().format();
  }
  return 0;
}
