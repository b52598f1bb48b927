#include "shm_ports.hpp"

#include <cstdlib>
#include <filesystem>

namespace mitl::cli {

namespace fs = std::filesystem;

bool is_port_file_of(const std::string& name, int domain) {
  for (const std::string prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
    if (name.rfind(prefix, 0) != 0) continue;
    const int port = std::atoi(name.c_str() + prefix.size());
    if (port >= 7400 + 250 * domain && port < 7400 + 250 * (domain + 1)) return true;
  }
  return false;
}

bool domain_has_port_files(int domain) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec))
    if (is_port_file_of(e.path().filename().string(), domain)) return true;
  return false;
}

void remove_stale_port_files(int domain) {
  (void)std::system("fastdds shm clean >/dev/null 2>&1");
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec))
    if (is_port_file_of(e.path().filename().string(), domain)) fs::remove(e.path(), ec);
}

}  // namespace mitl::cli
