// Bad Status samples ("mitl/status/<R>", read by the world) and Control samples
// ("mitl/control", read by every agent).
#include <array>

#include "bad_common.hpp"

namespace mitl::rogue {
namespace {
using namespace detail;
using mitl_wire::Control;
using mitl_wire::Status;

// AgentState values (wire_limits.hpp).
constexpr std::uint8_t kReady = 1, kRunning = 2, kExiting = 3;
// ControlCommand values.
constexpr std::uint8_t kStart = 1, kEnd = 2;

Status status(const Context& c, std::uint16_t robot, std::uint32_t pid, std::uint8_t state, std::uint32_t tick) {
  Status s;
  s.robot(robot);
  s.pid(pid);
  s.state(state);
  s.tick(tick);
  // The real agent's proof replayed (it holds only for the agent's own participant), or noise.
  if (!c.proof.empty()) {
    s.proof(c.proof);
  } else {
    std::vector<std::uint8_t> noise(32);
    for (auto& b : noise) b = static_cast<std::uint8_t>((*c.rng)());
    s.proof(noise);
  }
  return s;
}

/// A claim of `robot` whose proof is `bytes` long (the IDL bounds it to 32).
Status long_proof(const Context& c, std::size_t bytes) {
  Status s = status(c, c.robot, c.pid, kReady, 0);
  std::vector<std::uint8_t> proof = s.proof();
  proof.resize(bytes, 0xA5);
  s.proof(proof);
  return s;
}

// With the right robot id and (once sniffed) the real agent's proof replayed, an impossible pid
// must still be refused: 0, or one that turns negative as an int (0xffffffff is -1: kill(-1,
// ...) signals every process the caller may signal). Ready/Running are the states that claim
// the robot.
const std::array<Variant<Status>, 14> kStatus = {{
    {Category::ForeignId, [](const Context& c) { return status(c, kNotARobot, c.pid, kReady, 0); }},
    {Category::ForeignId, [](const Context& c) { return status(c, kMaxId, c.pid, kRunning, c.tick); }},
    {Category::ForeignId, [](const Context& c) { return status(c, stranger(c), c.pid, kReady, c.tick); }},
    {Category::ForeignId,
     [](const Context& c) { return status(c, c.other == c.robot ? kNotARobot : c.other, c.pid, kReady, 0); }},
    {Category::BadEnum, [](const Context& c) { return status(c, c.robot, c.pid, 4, c.tick); }},
    {Category::BadEnum, [](const Context& c) { return status(c, c.robot, c.pid, 255, c.tick); }},
    {Category::BadStatus, [](const Context& c) { return status(c, c.robot, 0, kExiting, c.tick); }},
    {Category::BadStatus, [](const Context& c) { return status(c, c.robot, 0, kReady, 0); }},
    {Category::BadStatus, [](const Context& c) { return status(c, c.robot, 0xFFFFFFFFu, kReady, 0); }},
    {Category::BadStatus, [](const Context& c) { return status(c, c.robot, 0xFFFFFFFFu, kRunning, c.tick); }},
    {Category::BadStatus, [](const Context& c) { return status(c, c.robot, 0x80000000u, kReady, kMaxTick); }},
    {Category::BadRun,
     [](const Context& c) {
       Status s = status(c, c.robot, c.pid, kReady, 0);
       s.proof({});  // claims without any proof
       return s;
     }},
    {Category::Oversize, [](const Context& c) { return long_proof(c, 33); }},
    {Category::Oversize, [](const Context& c) { return long_proof(c, 64 * 1024); }},
}};

Control control(std::uint8_t command, std::uint32_t tick, std::uint64_t run) {
  Control k;
  k.command(command);
  k.tick(tick);
  k.run_id(run);
  return k;
}

const std::array<Variant<Control>, 7> kControl = {{
    {Category::BadEnum, [](const Context& c) { return control(0, c.tick, run_or_random(c)); }},
    {Category::BadEnum, [](const Context& c) { return control(3, c.tick, run_or_random(c)); }},
    {Category::BadEnum, [](const Context& c) { return control(255, kMaxTick, run_or_random(c)); }},
    {Category::BadRun, [](const Context& c) { return control(kStart, 0, wrong_run(c)); }},
    {Category::BadRun, [](const Context& c) { return control(kEnd, c.tick, wrong_run(c)); }},
    // "The run is over" as of tick 0, while the run is well past it.
    {Category::BadTick,
     [](const Context& c) {
       return c.tick >= 10 ? control(kEnd, 0, run_or_random(c)) : control(kEnd, 0, wrong_run(c));
     }},
    {Category::BadTick, [](const Context& c) { return control(kStart, kMaxTick, run_or_random(c)); }},
}};

}  // namespace

std::size_t status_variants() { return kStatus.size(); }
std::size_t control_variants() { return kControl.size(); }
Category status_category(std::size_t i) { return kStatus.at(i).category; }
Category control_category(std::size_t i) { return kControl.at(i).category; }

Bad<Status> bad_status(std::size_t i, const Context& c) {
  const auto& v = kStatus.at(i);
  return finish(c, v.category, v.make(c));
}

Bad<Status> bad_claim(const Context& c) {
  static constexpr std::array<std::uint32_t, 3> kPids = {0xFFFFFFFFu, 0x80000000u, 0};
  const std::uint64_t r = (*c.rng)();
  const std::uint8_t state = (r >> 8) % 2 ? kReady : kRunning;
  return finish(c, Category::BadStatus, status(c, c.robot, kPids[r % kPids.size()], state, 0));
}

Bad<Control> bad_control(std::size_t i, const Context& c) {
  const auto& v = kControl.at(i);
  return finish(c, v.category, v.make(c));
}

}  // namespace mitl::rogue
