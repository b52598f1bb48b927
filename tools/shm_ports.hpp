#pragma once
/// \file shm_ports.hpp
/// Fast DDS's shared-memory port files of a DDS domain in /dev/shm (RTPS port mapping: ports
/// 7400 + 250 * domain .. +249), as `mitl launch` and `mitl experiment` clean them up.
#include <string>

namespace mitl::cli {

/// Whether /dev/shm entry `name` is a port file (or its mutex) of `domain`.
bool is_port_file_of(const std::string& name, int domain);
/// Whether /dev/shm holds any port file of `domain`.
bool domain_has_port_files(int domain);
/// Runs `fastdds shm clean`, then removes every port file of `domain`. Only for a domain whose
/// processes have all exited: a SIGKILLed participant leaves its port files behind, and the
/// clean does not always reclaim them.
void remove_stale_port_files(int domain);

}  // namespace mitl::cli
