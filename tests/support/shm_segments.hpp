#pragma once
// What Fast DDS's shared-memory transport leaves in /dev/shm, for the tests that check a run
// cleans up after itself.
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

namespace mitl::testing {

/// Every entry of /dev/shm, by file name.
inline std::set<std::string> shm_segments() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) out.insert(e.path().filename().string());
  return out;
}

/// Port segments ("fastrtps_port<N>...", "sem.fastrtps_port<N>...") of `domain` (RTPS port
/// mapping: 7400 + 250 * domain ... + 249) that are not in `before`.
inline std::set<std::string> new_port_segments(const std::set<std::string>& before, int domain) {
  std::set<std::string> out;
  for (const auto& name : shm_segments()) {
    if (before.count(name)) continue;
    for (const std::string prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
      if (name.rfind(prefix, 0) != 0) continue;
      const int port = std::atoi(name.c_str() + prefix.size());
      if (port >= 7400 + 250 * domain && port < 7400 + 250 * (domain + 1)) out.insert(name);
    }
  }
  return out;
}

}  // namespace mitl::testing
