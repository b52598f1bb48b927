#pragma once
/// \file diagnostic.hpp
/// Diagnostics for bad input: where (file, line, column, key) and what. Parsers return them
/// as values; they never print. `format()` renders one for humans, with a caret line when the
/// offending source text is known.
#include <string>

namespace mitl {

/// Half-open byte range [begin, end) inside a source text (e.g. a formula string).
struct SourceRange {
  int begin = 0;
  int end = 0;
  friend bool operator==(const SourceRange&, const SourceRange&) = default;
};

/// One problem found in user input.
struct Diagnostic {
  std::string file;         ///< input file, empty when the input did not come from a file
  int line = 0;             ///< 1-based line in `file`, 0 when unknown
  int column = 0;           ///< 1-based column in `file`, 0 when unknown
  std::string key;          ///< dotted key path of a structured input, e.g. "robots.R1.start"
  std::string message;      ///< what is wrong, one sentence, no trailing newline
  std::string source_line;  ///< the offending line of text (for the caret), may be empty
  int caret_begin = 0;      ///< 0-based column of the caret inside `source_line`
  int caret_length = 0;     ///< number of '^' characters; 0 means no caret line

  /// Renders "file:line:col: key 'k': message" followed, when `source_line` is set, by the
  /// source line and a caret line underneath the offending range.
  [[nodiscard]] std::string format() const;
};

}  // namespace mitl
