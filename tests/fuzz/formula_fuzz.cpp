// libFuzzer target: parse_formula never crashes or throws, and whatever parses prints to text
// that parses back to an equal formula.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "mitl/formula.hpp"
#include "mitl/formula_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const mitl::Result<mitl::Formula> parsed = mitl::parse_formula(text);
  if (!parsed) {
    const mitl::Diagnostic& d = parsed.error();
    if (d.message.empty() || d.caret_begin < 0 || static_cast<std::size_t>(d.caret_begin) > d.source_line.size()) {
      std::fprintf(stderr, "malformed diagnostic: %s\n", d.format().c_str());
      std::abort();
    }
    return 0;
  }
  const std::string printed = mitl::to_string(parsed.value());
  const mitl::Result<mitl::Formula> again = mitl::parse_formula(printed);
  if (!again) {
    std::fprintf(stderr, "printed formula does not parse: %s\n%s\n", printed.c_str(), again.error().format().c_str());
    std::abort();
  }
  if (!mitl::equal(parsed.value(), again.value())) {
    std::fprintf(stderr, "round trip changed the formula: %s -> %s\n", printed.c_str(),
                 mitl::to_string(again.value()).c_str());
    std::abort();
  }
  return 0;
}
