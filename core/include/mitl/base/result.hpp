#pragma once
/// \file result.hpp
/// `Result<T, E>`: a value or an expected failure (C++20 has no std::expected).
#include <utility>
#include <variant>

#include "mitl/base/diagnostic.hpp"
#include "mitl/base/error.hpp"

namespace mitl {

/// Holds either a value of type T or a failure of type E. Accessing the wrong alternative is
/// misuse and throws mitl::InvalidState.
template <class T, class E = Diagnostic>
class Result {
 public:
  /// Success.
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT(implicit)
  /// Failure.
  static Result failure(E error) { return Result(std::in_place_index<1>, std::move(error)); }

  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  /// The value; throws InvalidState when this holds a failure.
  [[nodiscard]] T& value() & { check(true); return std::get<0>(v_); }
  [[nodiscard]] const T& value() const& { check(true); return std::get<0>(v_); }
  [[nodiscard]] T&& value() && { check(true); return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() { return value(); }
  const T& operator*() const { return value(); }

  /// The failure; throws InvalidState when this holds a value.
  [[nodiscard]] const E& error() const { check(false); return std::get<1>(v_); }
  [[nodiscard]] E& error() { check(false); return std::get<1>(v_); }

 private:
  template <std::size_t I, class U>
  Result(std::in_place_index_t<I> tag, U&& u) : v_(tag, std::forward<U>(u)) {}
  void check(bool want_value) const {
    if (ok() != want_value) throw InvalidState(want_value ? "Result holds an error" : "Result holds a value");
  }
  std::variant<T, E> v_;
};

}  // namespace mitl
