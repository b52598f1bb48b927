// No secret, no run: mitl-world, mitl-heavy and mitl-agile started by hand refuse to start
// without the run's secret unless told --insecure, and a malformed secret is bad input whose
// message names where it came from but never repeats it (it may be a real secret with a typo).
// All of this happens before any DDS entity exists, so no process here touches the network.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "support/process_watch.hpp"
#include "mitl/protocol/run_secret.hpp"

namespace {

using mitl::testing::Child;
using mitl::testing::slurp;
using mitl::protocol::RunSecret;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kScenario = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml";
const std::string kHeavy = std::string(MITL_BINARY_DIR) + "/agents/mitl-heavy";
const std::string kAgile = std::string(MITL_BINARY_DIR) + "/agents/mitl-agile";

class SecretCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("MITL_RUN_ID");
    dir_ = fs::path(::testing::TempDir()) / ("mitl_secret_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    ::unsetenv("MITL_RUN_ID");
    fs::remove_all(dir_);
  }

  struct Run {
    std::optional<int> code;
    std::string output;
  };

  /// Runs `argv` (it inherits this process's environment) and returns its exit code and output.
  Run run(std::vector<std::string> argv) {
    const fs::path out = dir_ / "out.txt";
    Child child(std::move(argv), out);
    Run r;
    r.code = child.wait(20s);
    r.output = slurp(out);
    return r;
  }

  std::vector<std::string> world(std::vector<std::string> extra = {}) const {
    std::vector<std::string> a{MITL_DDS_WORLD, "--scenario", kScenario, "--out", (dir_ / "run").string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static std::vector<std::string> agent(const std::string& exe, const std::string& robot,
                                        std::vector<std::string> extra = {}) {
    std::vector<std::string> a{exe, "--scenario", kScenario, "--robot", robot};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  fs::path dir_;
};

TEST_F(SecretCli, WorldWithoutASecretRefusesToStart) {
  const Run r = run(world());
  EXPECT_EQ(r.code, std::optional<int>(2)) << r.output;
  EXPECT_NE(r.output.find("no run secret"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("$MITL_RUN_ID"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--run-id"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--insecure"), std::string::npos) << r.output;
  // Refused before it did anything: not even its output directory.
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(SecretCli, AgentsWithoutASecretRefuseToStart) {
  for (const auto& [exe, robot] : {std::pair{kHeavy, "R1"}, std::pair{kAgile, "R0"}}) {
    const Run r = run(agent(exe, robot));
    EXPECT_EQ(r.code, std::optional<int>(2)) << exe << ": " << r.output;
    EXPECT_NE(r.output.find("no run secret"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("$MITL_RUN_ID"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--insecure"), std::string::npos) << r.output;
  }
}

// The value is distinctive enough that any 8 characters of it in the output would be an echo.
TEST_F(SecretCli, MalformedSecretIsBadInputAndNotEchoed) {
  const std::string malformed = "9f3c51e0b7d24a86c1e5f09a3b7d6e2G";  // 31 digits and a G
  const std::string decimal = "12345678987654321";                     // the old 64-bit form
  for (const std::string& bad : {malformed, decimal}) {
    ::setenv("MITL_RUN_ID", bad.c_str(), 1);
    for (const std::vector<std::string>& argv : {world(), agent(kHeavy, "R1"), agent(kAgile, "R0")}) {
      const Run r = run(argv);
      EXPECT_EQ(r.code, std::optional<int>(2)) << argv[0] << ": " << r.output;
      EXPECT_NE(r.output.find("$MITL_RUN_ID"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("malformed"), std::string::npos) << r.output;
      EXPECT_EQ(r.output.find(bad.substr(0, 8)), std::string::npos) << "secret echoed: " << r.output;
      EXPECT_EQ(r.output.find(bad.substr(bad.size() - 8)), std::string::npos) << "secret echoed: " << r.output;
    }
    ::unsetenv("MITL_RUN_ID");
    // On the command line the message names the flag (and a flag wins over a good variable).
    ::setenv("MITL_RUN_ID", RunSecret::generate().hex().c_str(), 1);
    const Run r = run(world({"--run-id", bad}));
    EXPECT_EQ(r.code, std::optional<int>(2)) << r.output;
    EXPECT_NE(r.output.find("--run-id: malformed"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find(bad.substr(0, 8)), std::string::npos) << "secret echoed: " << r.output;
    ::unsetenv("MITL_RUN_ID");
  }
}

// A good secret, or --insecure, gets past the check: each run then stops at the next bad input
// (a robot that is not in the scenario), which shows the secret was not what stopped it.
TEST_F(SecretCli, ASecretOrInsecureGetsPastTheCheck) {
  const std::string secret = RunSecret::generate().hex();
  const std::vector<std::vector<std::string>> with_secret_in_env = {agent(kHeavy, "R9"), agent(kAgile, "R9")};
  ::setenv("MITL_RUN_ID", secret.c_str(), 1);
  for (const auto& argv : with_secret_in_env) {
    const Run r = run(argv);
    EXPECT_EQ(r.code, std::optional<int>(2)) << r.output;
    EXPECT_NE(r.output.find("--robot R9"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("secret"), std::string::npos) << r.output;
  }
  ::unsetenv("MITL_RUN_ID");
  for (const auto& argv : {agent(kHeavy, "R9", {"--run-id", secret}), agent(kHeavy, "R9", {"--insecure"}),
                           agent(kAgile, "R9", {"--insecure"})}) {
    const Run r = run(argv);
    EXPECT_EQ(r.code, std::optional<int>(2)) << r.output;
    EXPECT_NE(r.output.find("--robot R9"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("secret"), std::string::npos) << r.output;
  }
  // The world: a --delay for a robot that is not in the scenario.
  for (const auto& argv : {world({"--run-id", secret, "--delay", "R9:1"}), world({"--insecure", "--delay", "R9:1"})}) {
    const Run r = run(argv);
    EXPECT_EQ(r.code, std::optional<int>(2)) << r.output;
    EXPECT_NE(r.output.find("--delay R9:1"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("secret"), std::string::npos) << r.output;
  }
}

}  // namespace
