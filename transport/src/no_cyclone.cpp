// Built instead of transport/cyclone when MITL_WITH_CYCLONE is OFF: DdsBus and DdsWorldLink
// check vendor_available() first, so these are reached only through misuse.
#include "adapter.hpp"
#include "mitl/base/error.hpp"

namespace mitl::transport::detail {

std::unique_ptr<WorldAdapter> make_cyclone_world(const DdsConfig&, const std::vector<std::string>&) {
  throw InvalidArgument("this build has no Cyclone DDS transport (configure with -DMITL_WITH_CYCLONE=ON)");
}

std::unique_ptr<AgentAdapter> make_cyclone_agent(const DdsConfig&, const std::vector<std::string>&, const std::string&) {
  throw InvalidArgument("this build has no Cyclone DDS transport (configure with -DMITL_WITH_CYCLONE=ON)");
}

}  // namespace mitl::transport::detail
