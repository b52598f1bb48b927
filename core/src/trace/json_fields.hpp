#pragma once
// Typed access to the members of a parsed JSON document that reports what it cannot read as a
// Diagnostic keyed by its dotted path, instead of throwing: the trace reader's vocabulary.
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mitl/base/diagnostic.hpp"
#include "mitl/model/cell.hpp"

namespace mitl::trace_detail {

/// Ordered: robots and regions keep their file order (the roster order).
using Json = nlohmann::ordered_json;

/// A damaged trace could otherwise yield one diagnostic per tick per robot.
inline constexpr std::size_t kMaxDiagnostics = 1000;
/// Cell coordinates beyond this cannot come from a real grid and would overflow arithmetic.
inline constexpr std::int64_t kMaxCoord = std::int64_t{1} << 24;

/// "prefix.name", or "name" at the top level.
std::string join(const std::string& prefix, const char* name);
/// "prefix[i]".
std::string index(const std::string& prefix, std::size_t i);
/// What a value is, for messages: "a string", "an array", "the number 2.5", "null" ... Never
/// prints a container (a hostile one could be arbitrarily large or deep).
std::string describe(const Json& v);

/// Collects diagnostics (at most kMaxDiagnostics, then one that says so) and reads typed values.
/// Every reader takes the value (nullptr when absent) and the key it stands at; a nullptr is
/// reported as "missing". Each returns nullopt after reporting.
class Fields {
 public:
  explicit Fields(std::vector<Diagnostic>& out) : out_(out) {}

  void problem(const std::string& key, std::string message);
  /// Problems reported so far, the ones past the list's limit included: compare two counts to
  /// tell whether a part read cleanly.
  [[nodiscard]] std::size_t count() const { return reported_; }

  /// The member `name` of obj, nullptr when absent or obj is not an object.
  static const Json* member(const Json& obj, const char* name);
  /// Reports every key of obj that is not in `known`; `what` names the object ("a plan event").
  void unknown_keys(const Json& obj, const std::string& key, const std::vector<std::string>& known,
                    const std::string& what);

  std::optional<std::string> string(const Json* v, const std::string& key);
  std::optional<bool> boolean(const Json* v, const std::string& key);
  /// An integer in [lo, hi] (numbers with a fraction, and integers too large for int64, are not).
  std::optional<std::int64_t> integer(const Json* v, const std::string& key, std::int64_t lo, std::int64_t hi);
  /// A finite number >= 0.
  std::optional<double> non_negative(const Json* v, const std::string& key);
  /// [row, col], each in [-kMaxCoord, kMaxCoord]; whether it is on a grid is for the caller.
  std::optional<Cell> cell(const Json* v, const std::string& key);
  /// An array of strings.
  std::optional<std::vector<std::string>> strings(const Json* v, const std::string& key);
  /// An array of booleans.
  std::optional<std::vector<bool>> booleans(const Json* v, const std::string& key);
  /// The value when it is an object (nullptr otherwise, reported).
  const Json* object(const Json* v, const std::string& key);
  /// The value when it is an array (nullptr otherwise, reported).
  const Json* array(const Json* v, const std::string& key);

 private:
  std::vector<Diagnostic>& out_;
  std::size_t reported_ = 0;
};

}  // namespace mitl::trace_detail
