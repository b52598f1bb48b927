#pragma once
/// \file wire_size.hpp
/// The serialized size of a wire sample as both vendors put it on the wire (XCDR1, final
/// structs, with the 4-byte encapsulation header): what the readers' byte bounds
/// (wire_limits.hpp, kMax*SampleBytes) are compared against. Outbound convert() uses it to refuse
/// a sample of ours that every reader would refuse.
#include <cstddef>

#include "mitl/protocol/wire.hpp"

namespace mitl::protocol {

[[nodiscard]] std::size_t serialized_size(const wire::Observation& sample);
[[nodiscard]] std::size_t serialized_size(const wire::Decision& sample);
[[nodiscard]] std::size_t serialized_size(const wire::Status& sample);

}  // namespace mitl::protocol
