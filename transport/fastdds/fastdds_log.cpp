#include "fastdds_log.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <mutex>
#include <string>

#include "mitl/protocol/log.hpp"

namespace mitl::transport::detail {
namespace {
namespace dds = eprosima::fastdds::dds;

class LimitedConsumer final : public dds::LogConsumer {
 public:
  void Consume(const dds::Log::Entry& e) override {
    const char* category = e.context.category ? e.context.category : "?";
    const char* function = e.context.function ? e.context.function : "?";
    const char* kind = e.kind == dds::Log::Kind::Error ? "error" : e.kind == dds::Log::Kind::Warning ? "warning" : "info";
    std::string line = "Fast DDS " + std::string(kind) + " [" + category + "] " + e.message + " (" + function + ")";
    // The size bound of our readers (participant_factory.cpp): say what it means for the run.
    if (e.message.find("larger than the history payload size") != std::string::npos) {
      line = "rejected a sample over the protocol's size bound before reassembly: " + line;
    }
    protocol::log_limited(std::string("fastdds-") + category + "-" + function, line);
  }
};

}  // namespace

void route_fastdds_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<LimitedConsumer>());
  });
}

}  // namespace mitl::transport::detail
