#pragma once
/// \file yaml_reader.hpp
/// Typed, located access to a yaml-cpp document, used by the scenario loader. Every accessor
/// either returns a checked value or throws LoadFailure carrying a Diagnostic with file, line,
/// column, dotted key path and a caret under the offending text. Private to mitl_core.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mitl/base/diagnostic.hpp"

namespace mitl::detail {

/// Thrown by the reader on bad input; load_scenario() catches it and returns the Diagnostic.
/// An exception keeps the validation code a straight line of reads and checks; it never
/// crosses the public API.
struct LoadFailure {
  Diagnostic diagnostic;
};

/// A YAML value together with where it was found. yaml-cpp gives a null value (`key:` with
/// nothing after it) the mark of whatever follows, often the next line, so errors about a
/// null value point at its key instead.
struct Field {
  YAML::Node node;
  std::string path;    ///< dotted key path, e.g. "robots.R1.start"; empty for the root
  std::string name;    ///< the last key of `path` ("start")
  YAML::Mark key_mark; ///< mark of the key (or of the node itself for the root and list items)

  /// Mark of the value, or of the key when the value is null or carries no mark.
  [[nodiscard]] YAML::Mark mark() const;
  [[nodiscard]] bool is_null() const { return !node || node.IsNull(); }
};

/// The scenario text plus its file name: knows how to build located diagnostics.
class YamlSource {
 public:
  YamlSource(std::string_view text, std::string file);

  [[nodiscard]] std::string_view text() const { return text_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  /// Line `zero_based` of the text without its line terminator; empty when out of range.
  [[nodiscard]] std::string_view line(int zero_based) const;
  /// Number of lines of the text.
  [[nodiscard]] int line_count() const { return static_cast<int>(line_starts_.size()); }

  /// A diagnostic at a 0-based yaml-cpp mark (an invalid mark becomes line 1), with the source
  /// line and a caret of `caret_length` characters (clamped to the line).
  [[nodiscard]] Diagnostic diagnostic(const YAML::Mark& m, std::string key, std::string message,
                                      int caret_length = 1) const;
  /// A diagnostic at 1-based `line`/`column` (column 0: no caret).
  [[nodiscard]] Diagnostic diagnostic_at(int line, int column, std::string key, std::string message,
                                         int caret_length = 1) const;

  /// Throws LoadFailure for a problem with the value of `f`; the caret spans the value's token.
  [[noreturn]] void fail(const Field& f, std::string message) const;
  /// Throws LoadFailure for a problem with the key of `f` (bad or duplicate name, a key that
  /// is not allowed, a required key missing inside it).
  [[noreturn]] void fail_key(const Field& f, std::string message) const;
  /// Throws LoadFailure at an explicit mark.
  [[noreturn]] void fail_at(const YAML::Mark& m, std::string key, std::string message) const;

  /// Length of the scalar token that starts at `m` on its line (quotes included), at least 1.
  [[nodiscard]] int token_length(const YAML::Mark& m) const;
  /// 1-based line and column of the first character of a scalar's content: after the opening
  /// quote of a quoted scalar, on the first content line of a block scalar.
  [[nodiscard]] std::pair<int, int> content_start(const YAML::Mark& m) const;

 private:
  std::string_view text_;
  std::string file_;
  std::vector<std::size_t> line_starts_;
};

/// Deepest nesting of flow collections ('[' and '{' outside quotes and comments), and where
/// that depth was first exceeded past `limit` (0-based byte offset, or npos when it was not).
struct NestingScan {
  int max_depth = 0;
  std::size_t exceeded_at = std::string_view::npos;
};
NestingScan scan_flow_nesting(std::string_view text, int limit);

/// Byte offset of the first document marker ("---" or "..." at the start of a line) that
/// follows content, i.e. where a second YAML document would begin; npos when there is none.
/// The loader parses a single document with YAML::Load and refuses further ones up front,
/// because yaml-cpp 0.7's LoadAll never returns on some inputs (a lone ",").
std::size_t find_second_document(std::string_view text);
/// True when the text holds anything besides blank lines, comments, directives and markers.
bool has_content(std::string_view text);

/// The one YAML document of `src`, or LoadFailure at the offending place: flow nesting deeper
/// than `max_nesting` (checked before yaml-cpp sees the text, whose recursion it would
/// exhaust), a second document, a syntax error, or no content at all. `what` names the file's
/// kind in the messages ("scenario", "campaign").
YAML::Node load_single_document(const YamlSource& src, std::string_view what, int max_nesting);

/// Entries of the mapping `f` in file order. Every key must be a scalar, appear once, and
/// (unless `allowed` is empty, meaning user-chosen names) be one of `allowed`.
std::vector<Field> read_map(const YamlSource& src, const Field& f, std::initializer_list<std::string_view> allowed);
/// The entry named `key`, or nullptr.
const Field* find_entry(const std::vector<Field>& entries, std::string_view key);
/// The entry named `key`; a missing key is reported at the key of `parent`.
const Field& require_entry(const YamlSource& src, const std::vector<Field>& entries, std::string_view key,
                           const Field& parent);

/// A plain decimal integer in [lo, hi]. Quoted strings, fractions, exponents and values that
/// overflow are errors, not conversions.
long long read_int(const YamlSource& src, const Field& f, long long lo, long long hi);
/// A finite plain number (integer or decimal) in [lo, hi].
double read_number(const YamlSource& src, const Field& f, double lo, double hi);
/// Any scalar, as text.
std::string read_string(const YamlSource& src, const Field& f);
/// true / false (also True, TRUE, False, FALSE).
bool read_bool(const YamlSource& src, const Field& f);
/// A scalar that must be one of `choices`.
std::string read_choice(const YamlSource& src, const Field& f, std::initializer_list<std::string_view> choices);
/// A two-element sequence of integers, each in [-1e9, 1e9]: `[row, col]` or `[lo, hi]`.
std::pair<int, int> read_int_pair(const YamlSource& src, const Field& f, std::string_view shape);

}  // namespace mitl::detail
