/// \file echo_agent.cpp
/// mitl_dds_echo_agent: a minimal agent process for the DDS integration tests. It follows its
/// observations over DdsWorldLink and answers each one deterministically:
///  - next = the observed cell (it never moves),
///  - one Ack per inbox message (ack_seq = its seq, every request accepted),
///  - on ticks divisible by 10, one Requests message to its first linked robot.
/// Exit codes: 0 run ended, 3 dropped, 4 world lost, 5 timeout, 2 bad arguments.
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "mitl/base/error.hpp"
#include "mitl/transport/dds_world_link.hpp"
#include "mitl/protocol/run_secret.hpp"

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, sep);) out.push_back(item);
  return out;
}

mitl::Decision answer(const mitl::Observation& obs, const std::string& self, std::uint32_t& seq) {
  mitl::Decision d;
  d.tick = obs.tick;
  d.next = obs.cell;
  for (const mitl::RadioMessage& m : obs.inbox) {
    mitl::RadioMessage ack;
    ack.sender = self;
    ack.recipient = m.sender;
    ack.seq = ++seq;
    ack.kind = mitl::MessageKind::Ack;
    ack.ack_seq = m.seq;
    ack.accepted.assign(m.requests.size(), true);
    d.outbox.push_back(std::move(ack));
  }
  if (obs.tick % 10 == 0 && !obs.linked.empty()) {
    mitl::RadioMessage req;
    req.sender = self;
    req.recipient = obs.linked.front();
    req.seq = ++seq;
    req.kind = mitl::MessageKind::Requests;
    req.requests.push_back({self, obs.linked.front(),
                            "F[0,5] " + obs.linked.front() + "@" + mitl::to_string(obs.cell)});
    d.outbox.push_back(std::move(req));
  }
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS echo agent for the mitl transport tests"};
  mitl::transport::LinkOptions options;
  std::string roster;
  std::string run_id;
  int lease_ms = 2000;
  int timeout_ms = 10000;
  app.add_option("--robot", options.robot, "this robot's name")->required();
  app.add_option("--roster", roster, "comma separated robot names, scenario order")->required();
  app.add_option("--domain", options.dds.domain_id, "DDS domain id")->required();
  app.add_option("--rows", options.grid.rows)->required();
  app.add_option("--cols", options.grid.cols)->required();
  // A test helper: with no secret (flag or $MITL_RUN_ID) it follows the first world heard.
  app.add_option("--run-id", run_id, "the run's secret, 32 lowercase hex digits (default: $MITL_RUN_ID, else none)");
  app.add_option("--profile", options.dds.profile_file, "Fast DDS XML profile file");
  app.add_option("--lease-ms", lease_ms, "writer liveliness lease");
  app.add_option("--timeout-ms", timeout_ms, "startup and idle timeout");
  CLI11_PARSE(app, argc, argv);
  options.roster = split(roster, ',');
  const mitl::protocol::RunSecretInput secret = mitl::protocol::read_run_secret(
      app.count("--run-id") > 0 ? std::optional<std::string>(run_id) : std::nullopt);
  if (!secret.error.empty()) {
    std::cerr << "mitl_dds_echo_agent: " << secret.error << "\n";
    return 2;
  }
  options.secret = secret.secret;
  options.dds.lease = std::chrono::milliseconds(lease_ms);
  options.dds.announcement = std::chrono::milliseconds(std::max(lease_ms / 4, 1));
  options.startup_timeout = options.idle_timeout = std::chrono::milliseconds(timeout_ms);

  try {
    mitl::transport::DdsWorldLink link(options);
    std::uint32_t seq = 0;
    while (auto obs = link.next()) link.reply(answer(*obs, options.robot, seq));
    switch (link.end_reason()) {
      case mitl::transport::LinkEnd::Ended: return 0;
      case mitl::transport::LinkEnd::Dropped: return 3;
      case mitl::transport::LinkEnd::WorldLost: return 4;
      case mitl::transport::LinkEnd::Timeout: return 5;
      case mitl::transport::LinkEnd::Failed:
      case mitl::transport::LinkEnd::None: break;
    }
    return 1;
  } catch (const mitl::Error& e) {
    std::cerr << "mitl_dds_echo_agent: " << e.what() << "\n";
    return 2;
  }
}
