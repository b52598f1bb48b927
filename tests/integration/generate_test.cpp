// `mitl generate` as users run it: the file it writes passes `mitl check` and `mitl sim`, stdout
// and --out give the same bytes, and bad options end with exit code 2 and a message naming them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/shell.hpp"

namespace {

namespace fs = std::filesystem;
using mitl::testing::run_shell;
const std::string kCli = MITL_CLI;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

class Generate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mitl_generate_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Generate, WritesAScenarioThatChecksAndRunsWithEveryMissionHeld) {
  const fs::path file = dir_ / "s.yaml";
  const auto gen = run_shell(kCli + " generate --robots 6 --region-size 6x7 --obstacles 0.2 --seed 3 --out " +
                             file.string());
  ASSERT_EQ(gen.code, 0) << gen.output;
  EXPECT_NE(gen.output.find("6 heavy robots"), std::string::npos) << gen.output;
  const auto check = run_shell(kCli + " check " + file.string());
  ASSERT_EQ(check.code, 0) << check.output;
  EXPECT_NE(check.output.find("valid"), std::string::npos);
  EXPECT_EQ(check.output.find("warning"), std::string::npos) << check.output;
  const auto sim = run_shell(kCli + " sim " + file.string() + " --out " + (dir_ / "run").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  EXPECT_NE(sim.output.find("all missions hold"), std::string::npos) << sim.output;
  EXPECT_TRUE(fs::exists(dir_ / "run" / "trace.json"));
}

TEST_F(Generate, StdoutAndOutGiveTheSameBytes) {
  const fs::path file = dir_ / "a.yaml";
  ASSERT_EQ(run_shell(kCli + " generate --robots 5 --seed 9 --collab task --out " + file.string()).code, 0);
  const fs::path piped = dir_ / "b.yaml";
  // run_shell() adds 2>&1; the subshell keeps the figures on stderr out of the file.
  ASSERT_EQ(run_shell("(" + kCli + " generate --robots 5 --seed 9 --collab task 2>/dev/null > " + piped.string() + ")").code, 0);
  EXPECT_EQ(slurp(file), slurp(piped));
  EXPECT_FALSE(slurp(file).empty());
}

TEST_F(Generate, BadOptionsAreExitTwoNamingTheOption) {
  struct Case {
    std::string args, names;
  };
  for (const Case& c : {Case{"--robots 0", "--robots"}, Case{"--region-size 8y8", "--region-size"},
                        Case{"--region-size 1x8", "--region-size"}, Case{"--obstacles 1.5", "--obstacles"},
                        Case{"--obstacles 0.9 --region-size 2x5", "--obstacles"},
                        Case{"--robots 1024 --region-size 200", "--robots"}, Case{"--metric taxicab", "--metric"},
                        Case{"--collab both", "--collab"}, Case{"--out /nonexistent-dir/s.yaml", "--out"}}) {
    const auto r = run_shell("(" + kCli + " generate " + c.args + " 2>&1 > /dev/null)");
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.names), std::string::npos) << c.args << ": " << r.output;
  }
}

}  // namespace
