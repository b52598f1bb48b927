// libFuzzer target: parse_formula never crashes or throws, every interval it builds is well
// formed (finite lower bound, lo <= hi unless unbounded), and whatever parses prints to text
// that parses back to an equal formula and prints the same again.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/formula/formula.hpp"
#include "mitl/formula/formula_parser.hpp"

namespace {

/// Whether every interval in f is one the grammar can spell: [a,b] with a <= b or [a,inf).
/// Iterative: the parser's depth limit is 200, but a walk should not rely on it.
bool intervals_well_formed(const mitl::Formula& f) {
  std::vector<const mitl::Node*> stack{f.get()};
  while (!stack.empty()) {
    const mitl::Node* n = stack.back();
    stack.pop_back();
    const bool temporal = n->op == mitl::Op::Eventually || n->op == mitl::Op::Always || n->op == mitl::Op::Until;
    if (temporal && (n->interval.lo.infinite || (!n->interval.unbounded() && n->interval.hi < n->interval.lo)))
      return false;
    for (const auto& k : n->kids) stack.push_back(k.get());
  }
  return true;
}

}  // namespace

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
  if (!intervals_well_formed(parsed.value())) {
    std::fprintf(stderr, "parser built an ill-formed interval: %s\n", mitl::to_string(parsed.value()).c_str());
    std::abort();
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
  // The printed form is canonical ([a,inf] and the infinity sign print as [a,inf)).
  if (mitl::to_string(again.value()) != printed) {
    std::fprintf(stderr, "printing is not a fixed point: %s -> %s\n", printed.c_str(),
                 mitl::to_string(again.value()).c_str());
    std::abort();
  }
  return 0;
}
