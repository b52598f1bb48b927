#include "json_fields.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mitl::trace_detail {

std::string join(const std::string& prefix, const char* name) { return prefix.empty() ? name : prefix + "." + name; }

std::string index(const std::string& prefix, std::size_t i) { return prefix + "[" + std::to_string(i) + "]"; }

std::string describe(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case Json::value_t::string: return "a string";
    case Json::value_t::array: return "an array";
    case Json::value_t::object: return "an object";
    case Json::value_t::binary: return "binary data";
    case Json::value_t::discarded: return "nothing";
    default: return "the number " + v.dump();  // a scalar: dump() is short and cannot recurse
  }
}

void Fields::problem(const std::string& key, std::string message) {
  ++reported_;
  if (out_.size() < kMaxDiagnostics) {
    Diagnostic d;
    d.key = key;
    d.message = std::move(message);
    out_.push_back(std::move(d));
  } else if (out_.size() == kMaxDiagnostics) {
    Diagnostic d;
    d.message = "too many problems; the rest are not listed";
    out_.push_back(std::move(d));
  }
}

const Json* Fields::member(const Json& obj, const char* name) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(name);
  return it == obj.end() ? nullptr : &*it;
}

void Fields::unknown_keys(const Json& obj, const std::string& key, const std::vector<std::string>& known,
                          const std::string& what) {
  if (!obj.is_object()) return;
  for (const auto& item : obj.items())
    if (std::find(known.begin(), known.end(), item.key()) == known.end())
      problem(key, "unknown key '" + item.key() + "' in " + what);
}

std::optional<std::string> Fields::string(const Json* v, const std::string& key) {
  if (!v) {
    problem(key, "missing");
    return std::nullopt;
  }
  if (!v->is_string()) {
    problem(key, "expected a string, not " + describe(*v));
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::optional<bool> Fields::boolean(const Json* v, const std::string& key) {
  if (!v) {
    problem(key, "missing");
    return std::nullopt;
  }
  if (!v->is_boolean()) {
    problem(key, "expected true or false, not " + describe(*v));
    return std::nullopt;
  }
  return v->get<bool>();
}

std::optional<std::int64_t> Fields::integer(const Json* v, const std::string& key, std::int64_t lo, std::int64_t hi) {
  if (!v) {
    problem(key, "missing");
    return std::nullopt;
  }
  const std::string range = "an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
  std::optional<std::int64_t> x;
  if (v->is_number_unsigned()) {
    const auto u = v->get<std::uint64_t>();
    if (u <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) x = static_cast<std::int64_t>(u);
  } else if (v->is_number_integer()) {
    x = v->get<std::int64_t>();
  }
  if (!x) {
    problem(key, "expected " + range + ", not " + describe(*v));
    return std::nullopt;
  }
  if (*x < lo || *x > hi) {
    problem(key, "expected " + range + ", not " + std::to_string(*x));
    return std::nullopt;
  }
  return x;
}

std::optional<double> Fields::non_negative(const Json* v, const std::string& key) {
  if (!v) {
    problem(key, "missing");
    return std::nullopt;
  }
  if (!v->is_number() || !std::isfinite(v->get<double>()) || v->get<double>() < 0) {
    problem(key, "expected a number >= 0, not " + describe(*v));
    return std::nullopt;
  }
  return v->get<double>();
}

std::optional<Cell> Fields::cell(const Json* v, const std::string& key) {
  if (!v) {
    problem(key, "missing");
    return std::nullopt;
  }
  if (!v->is_array() || v->size() != 2) {
    problem(key, "expected [row, col], not " + describe(*v) + (v->is_array() ? " of " + std::to_string(v->size()) : ""));
    return std::nullopt;
  }
  const auto r = integer(&(*v)[0], index(key, 0), -kMaxCoord, kMaxCoord);
  const auto c = integer(&(*v)[1], index(key, 1), -kMaxCoord, kMaxCoord);
  if (!r || !c) return std::nullopt;
  return Cell{static_cast<int>(*r), static_cast<int>(*c)};
}

std::optional<std::vector<std::string>> Fields::strings(const Json* v, const std::string& key) {
  const Json* a = array(v, key);
  if (!a) return std::nullopt;
  std::vector<std::string> out;
  out.reserve(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto s = string(&(*a)[i], index(key, i));
    if (!s) return std::nullopt;
    out.push_back(std::move(*s));
  }
  return out;
}

std::optional<std::vector<bool>> Fields::booleans(const Json* v, const std::string& key) {
  const Json* a = array(v, key);
  if (!a) return std::nullopt;
  std::vector<bool> out;
  out.reserve(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto b = boolean(&(*a)[i], index(key, i));
    if (!b) return std::nullopt;
    out.push_back(*b);
  }
  return out;
}

const Json* Fields::object(const Json* v, const std::string& key) {
  if (!v) {
    problem(key, "missing");
    return nullptr;
  }
  if (!v->is_object()) {
    problem(key, "expected an object, not " + describe(*v));
    return nullptr;
  }
  return v;
}

const Json* Fields::array(const Json* v, const std::string& key) {
  if (!v) {
    problem(key, "missing");
    return nullptr;
  }
  if (!v->is_array()) {
    problem(key, "expected an array, not " + describe(*v));
    return nullptr;
  }
  return v;
}

}  // namespace mitl::trace_detail
