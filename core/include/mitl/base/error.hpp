#pragma once
/// \file error.hpp
/// The one exception hierarchy of mitl-core. Exceptions signal *misuse* (a caller broke a
/// documented precondition); expected failures such as parse errors or infeasible plans are
/// returned as values (see result.hpp).
#include <stdexcept>
#include <string>

namespace mitl {

/// Base of every exception thrown by mitl-core.
class Error : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// A function was called with an argument outside its documented domain.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// An object was used in a state that does not allow the call.
class InvalidState : public Error {
 public:
  using Error::Error;
};

}  // namespace mitl
