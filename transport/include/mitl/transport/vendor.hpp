#pragma once
/// \file vendor.hpp
/// Which DDS implementation a process speaks through. Both put the same samples on the same
/// topics with the same QoS (idl/mitl.idl, XCDR1), so processes of one run may mix them.
#include <optional>
#include <string>
#include <string_view>

namespace mitl::transport {

enum class Vendor {
  FastDds,  ///< eProsima Fast DDS 2.9 (transport/fastdds)
  Cyclone,  ///< Eclipse Cyclone DDS 0.10 through its C API (transport/cyclone)
};

/// "fastdds" or "cyclone".
[[nodiscard]] inline std::string to_string(Vendor v) { return v == Vendor::FastDds ? "fastdds" : "cyclone"; }

/// The vendor `name` spells ("fastdds", "cyclone"); nullopt for anything else.
[[nodiscard]] inline std::optional<Vendor> parse_vendor(std::string_view name) {
  if (name == "fastdds") return Vendor::FastDds;
  if (name == "cyclone") return Vendor::Cyclone;
  return std::nullopt;
}

/// Whether this build carries `v` (Cyclone is optional: MITL_WITH_CYCLONE).
[[nodiscard]] bool vendor_available(Vendor v);

}  // namespace mitl::transport
