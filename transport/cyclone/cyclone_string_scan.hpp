#pragma once
/// \file cyclone_string_scan.hpp
/// Finds strings with a NUL inside in a serialized sample. Cyclone's deserializer accepts a
/// string whose length prefix covers bytes after a NUL, as long as the last byte is NUL, and
/// hands it out as a C string, i.e. cut at the first NUL: "F[0,5] R1@(1,1)\0<garbage>" would
/// arrive as a plausible formula. Fast DDS keeps the whole std::string, and protocol/convert
/// rejects it. To treat the same bytes the same way with both vendors, the Cyclone readers
/// look at the serialized form first (take_next(), cyclone_reader.hpp) and drop such samples.
///
/// The scan walks the type's idlc instructions (dds_topic_descriptor_t::m_ops) the way
/// Cyclone's own normalizer (ddsi_cdrstream.c, 0.10) walks them, for the constructs a @final
/// IDL without unions, arrays, enums and optionals consists of: primitives, strings, structs
/// and (bounded) sequences of them, in XCDR1 and XCDR2. scannable() says whether a type stays
/// within that; the adapters check it once at start-up.
#include <cstddef>
#include <cstdint>

namespace mitl::transport::cyclone {

enum class StringScan {
  Clean,        ///< every string ends at its first NUL
  EmbeddedNul,  ///< some string has a NUL before its last byte
  Unreadable,   ///< not a serialized sample of this type (or a construct the scan does not know)
};

/// Scans `payload` (`size` bytes: the 4-byte encapsulation header, then the data, as
/// ddsi_serdata_to_ser gives them) of a sample of the type described by `ops`.
[[nodiscard]] StringScan scan_strings(const std::uint32_t* ops, const unsigned char* payload, std::size_t size);

/// Whether scan_strings() knows every instruction reachable from `ops`.
[[nodiscard]] bool scannable(const std::uint32_t* ops);

}  // namespace mitl::transport::cyclone
