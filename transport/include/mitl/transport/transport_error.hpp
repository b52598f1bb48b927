#pragma once
/// \file transport_error.hpp
/// The one exception the transport adds to mitl's hierarchy (mitl/base/error.hpp covers misuse).
#include <stdexcept>

namespace mitl::transport {

/// The middleware failed at run time (participant, topic or endpoint creation). Not misuse:
/// typically the environment (ports, /dev/shm, a bad security setup).
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mitl::transport
