#pragma once
// One cell of a results table (results_table.cpp, planning_study.cpp) and how it is written:
// CSV text (RFC 4180 quoting) and JSON. Private to core/src/experiment.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace mitl::detail {

/// `digits` says how a double is printed in the CSV (-1: 6 significant digits, otherwise that
/// many decimals). A plain struct: GCC 12 warns falsely about a variant here.
struct TableValue {
  enum Kind { Null, Bool, Int, Double, Text, List } kind = Null;
  bool b = false;
  long long i = 0;
  double d = 0;
  std::string s;
  std::vector<std::string> list;
  int digits = -1;
};

inline TableValue none() { return {}; }
inline TableValue boolean(bool x) { TableValue v; v.kind = TableValue::Bool; v.b = x; return v; }
inline TableValue integer(long long x) { TableValue v; v.kind = TableValue::Int; v.i = x; return v; }
inline TableValue real(double x, int digits = -1) {
  TableValue v;
  v.kind = TableValue::Double;
  v.d = x;
  v.digits = digits;
  return v;
}
inline TableValue text(std::string x) { TableValue v; v.kind = TableValue::Text; v.s = std::move(x); return v; }
inline TableValue list(std::vector<std::string> x) { TableValue v; v.kind = TableValue::List; v.list = std::move(x); return v; }

/// The value, or null when absent (integers as Int, floating point as Double).
template <class T>
TableValue opt(const std::optional<T>& x) {
  if (!x) return none();
  if constexpr (std::is_floating_point_v<T>) return real(*x);
  else return integer(static_cast<long long>(*x));
}

/// `s` as one CSV field: quoted (inner quotes doubled) when it holds a comma, quote or newline.
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

/// The CSV text of `x`: empty for null, a list joined with ';'.
inline std::string csv_text(const TableValue& x) {
  switch (x.kind) {
    case TableValue::Null: return {};
    case TableValue::Bool: return x.b ? "true" : "false";
    case TableValue::Int: return std::to_string(x.i);
    case TableValue::Double: {
      char buf[64];
      if (x.digits < 0) std::snprintf(buf, sizeof buf, "%.6g", x.d);
      else std::snprintf(buf, sizeof buf, "%.*f", x.digits, x.d);
      return buf;
    }
    case TableValue::Text: return csv_field(x.s);
    case TableValue::List: {
      std::string out;
      for (const auto& s : x.list) out += (out.empty() ? "" : ";") + s;
      return csv_field(out);
    }
  }
  return {};
}

/// The JSON value of `x` (null, boolean, number, string, array of strings).
inline nlohmann::ordered_json json_value(const TableValue& x) {
  switch (x.kind) {
    case TableValue::Null: return nullptr;
    case TableValue::Bool: return x.b;
    case TableValue::Int: return x.i;
    case TableValue::Double: return x.d;
    case TableValue::Text: return x.s;
    case TableValue::List: return x.list;
  }
  return nullptr;
}

}  // namespace mitl::detail
