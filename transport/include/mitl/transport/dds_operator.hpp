#pragma once
/// \file dds_operator.hpp
/// An operator's participant for live tasks (`mitl task`, docs/design.md §3c): a writer of
/// "mitl/task" and a reader of "mitl/task_reply" over Fast DDS (a world on either vendor hears
/// it), with the rules of protocol::TaskOperator (task_desk.hpp).
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "mitl/transport/dds_config.hpp"

namespace mitl::transport {

class DdsOperator {
 public:
  /// Creates the participant and its two endpoints. Throws TransportError when the middleware
  /// refuses, EntropyError when no nonce can be drawn.
  DdsOperator(const DdsConfig& config, std::vector<std::string> roster, protocol::RunSecret secret);
  ~DdsOperator();
  DdsOperator(const DdsOperator&) = delete;
  DdsOperator& operator=(const DdsOperator&) = delete;

  /// Gives `mission` to `robot` (protocol::TaskOperator::give): the tick it arrives at, or why
  /// not.
  Result<Tick, std::string> give(const std::string& robot, const std::string& mission, std::chrono::milliseconds timeout);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace mitl::transport
