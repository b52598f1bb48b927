#include "mitl/base/diagnostic.hpp"

namespace mitl {

std::string Diagnostic::format() const {
  std::string out;
  if (!file.empty()) out += file + ":";
  if (line > 0) {
    out += std::to_string(line) + ":";
    if (column > 0) out += std::to_string(column) + ":";
  }
  if (!out.empty()) out += " ";
  if (!key.empty()) out += "key '" + key + "': ";
  out += message;
  if (!source_line.empty() && caret_length > 0) {
    out += "\n  " + source_line + "\n  " + std::string(static_cast<std::size_t>(caret_begin), ' ') +
           std::string(static_cast<std::size_t>(caret_length), '^');
  }
  return out;
}

}  // namespace mitl
