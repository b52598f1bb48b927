// `mitl render` end to end: simulate the paper's case study with `mitl sim`, render its trace,
// and check the pictures; damaged traces and an out-of-range --tick end with exit 2 and a
// message naming the file (and the key), never with a crash.
#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp
#include <sys/wait.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "mitl/trace/trace_reader.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// Single-quoted for /bin/sh; the paths used here never contain a quote.
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + needle.size())) ++n;
  return n;
}

/// Starts like an SVG document and ends with its closing tag.
bool looks_like_svg(const std::string& text) {
  std::string tail = text;
  while (!tail.empty() && std::isspace(static_cast<unsigned char>(tail.back()))) tail.pop_back();
  const bool head = text.rfind("<?xml", 0) == 0 || text.rfind("<svg", 0) == 0;
  return head && tail.size() >= 6 && tail.compare(tail.size() - 6, 6, "</svg>") == 0 && text.find("<svg") != std::string::npos;
}

struct Outcome {
  int code = -1;  ///< exit status, -1 when the process did not exit normally (a crash)
  std::string out, err;
};

/// Each test works in its own mkdtemp directory, removed with everything in it afterwards.
class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "mitl_render_test_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Runs `mitl ARGS` with stdout and stderr captured in files of the temp directory.
  Outcome mitl(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = q(MITL_CLI) + " " + args + " >" + q(out) + " 2>" + q(err);
    const int status = std::system(cmd.c_str());
    Outcome r;
    if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  /// The case study's trace, simulated once per test.
  fs::path trace() {
    const fs::path scenario = fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/paper_case_study.yaml";
    const Outcome sim = mitl("sim " + q(scenario) + " --out " + q(dir_ / "sim"));
    EXPECT_EQ(sim.code, 0) << sim.err;
    return dir_ / "sim" / "trace.json";
  }

  fs::path dir_;
};

TEST_F(RenderTest, RendersTheCaseStudy) {
  const fs::path tr = trace();
  const Json j = Json::parse(slurp(tr));
  Json::number_integer_t collect_tick = -1;  // a tick at which two robots are linked
  for (const Json& e : j["events"])
    if (e["type"] == "collect" && collect_tick < 0) collect_tick = e["tick"].get<Json::number_integer_t>();
  ASSERT_GE(collect_tick, 0) << "the case study should have collect events";
  const std::string tick = std::to_string(collect_tick);

  const fs::path out = dir_ / "pictures";
  const Outcome r = mitl("render " + q(tr) + " --out " + q(out) + " --tick " + tick);
  ASSERT_EQ(r.code, 0) << r.err;

  std::vector<std::string> names = {"map.svg", "overview.svg", "snapshot_" + tick + ".svg"};
  for (const auto& [name, robot] : j["robots"].items()) names.push_back("robot_" + name + ".svg");
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(fs::is_regular_file(out / name));
    EXPECT_TRUE(looks_like_svg(slurp(out / name)));
    EXPECT_NE(r.out.find((out / name).string()), std::string::npos) << "stdout lists the written files:\n" << r.out;
  }

  const std::string overview = slurp(out / "overview.svg");
  EXPECT_EQ(count(overview, "<polyline"), j["robots"].size()) << "one path per robot";
  EXPECT_NE(overview.find("stroke-dasharray"), std::string::npos) << "the agile robot's path is dashed";
  EXPECT_NE(slurp(out / "robot_R0.svg").find("round 2"), std::string::npos) << "agile rounds split at the last collect";
  EXPECT_NE(slurp(out / "robot_R1.svg").find("heavy-duty robot R1"), std::string::npos);
  EXPECT_NE(slurp(out / ("snapshot_" + tick + ".svg")).find("linked:"), std::string::npos) << "a collect is sent over a link";

  // Deterministic: a second rendering is byte-identical.
  const Outcome again = mitl("render " + q(tr) + " --out " + q(dir_ / "again") + " --tick " + tick);
  ASSERT_EQ(again.code, 0) << again.err;
  for (const std::string& name : names) EXPECT_EQ(slurp(out / name), slurp(dir_ / "again" / name)) << name;
}

TEST_F(RenderTest, TheOldDensePathFormRendersTheSame) {
  // A trace written before paths were stored as their changes: one [row, col] per tick.
  const fs::path tr = trace();
  const std::string text = slurp(tr);
  auto read = mitl::read_trace(text);
  ASSERT_TRUE(read.ok());
  Json j = Json::parse(text);
  for (auto& [name, robot] : j["robots"].items()) {
    Json path = Json::array();
    for (mitl::Cell c : read->recording.paths.at(name).to_dense()) path.push_back(Json::array({c.row, c.col}));
    robot["path"] = std::move(path);
  }
  const fs::path dense = dir_ / "dense.json";
  spit(dense, j.dump(2));
  ASSERT_EQ(mitl("render " + q(tr) + " --out " + q(dir_ / "compact") + " --tick 40").code, 0);
  const Outcome r = mitl("render " + q(dense) + " --out " + q(dir_ / "dense") + " --tick 40");
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir_ / "compact")) {
    EXPECT_EQ(slurp(entry.path()), slurp(dir_ / "dense" / entry.path().filename())) << entry.path().filename();
    ++files;
  }
  EXPECT_GE(files, 8U);
}

TEST_F(RenderTest, WithoutTickThereIsNoSnapshot) {
  const Outcome r = mitl("render " + q(trace()) + " --out " + q(dir_ / "pictures"));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& entry : fs::directory_iterator(dir_ / "pictures"))
    EXPECT_EQ(entry.path().filename().string().rfind("snapshot_", 0), std::string::npos) << entry.path();
}

/// Expects exit 2 with stderr naming the file and containing `key`.
void expect_bad(const Outcome& r, const fs::path& file, const std::string& key) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(key), std::string::npos) << "expected '" << key << "' in: " << r.err;
}

TEST_F(RenderTest, BadInputIsExitTwoNamingTheFileAndKey) {
  const fs::path garbage = dir_ / "garbage.json";
  spit(garbage, "this is {{ not JSON");
  expect_bad(mitl("render " + q(garbage) + " --out " + q(dir_ / "o")), garbage, "not valid JSON");

  const fs::path no_format = dir_ / "no_format.json";
  spit(no_format, R"({"scenario": "x", "robots": {}})");
  expect_bad(mitl("render " + q(no_format) + " --out " + q(dir_ / "o")), no_format, "format");

  const fs::path missing = dir_ / "does_not_exist.json";
  expect_bad(mitl("render " + q(missing) + " --out " + q(dir_ / "o")), missing, "no such file");

  const fs::path tr = trace();
  const Json good = Json::parse(slurp(tr));
  const auto damaged = [&](const std::string& name, auto edit) {
    Json j = good;
    edit(j);
    spit(dir_ / name, j.dump());
    return dir_ / name;
  };
  const fs::path wrong_tag = damaged("tag.json", [](Json& j) { j["format"] = "mitl-trace/2"; });
  expect_bad(mitl("render " + q(wrong_tag) + " --out " + q(dir_ / "o")), wrong_tag, "format");
  const fs::path bad_cell =
      damaged("cell.json", [](Json& j) { j["robots"]["R1"]["path"]["changes"][3] = "north"; });
  expect_bad(mitl("render " + q(bad_cell) + " --out " + q(dir_ / "o")), bad_cell, "robots.R1.path.changes[3]");
  const fs::path bad_dense =
      damaged("dense.json", [](Json& j) { j["robots"]["R1"]["path"] = Json::array({{0, 0}, "north"}); });
  expect_bad(mitl("render " + q(bad_dense) + " --out " + q(dir_ / "o")), bad_dense, "robots.R1.path[1]");
  const fs::path no_map = damaged("map.json", [](Json& j) { j.erase("map"); });
  expect_bad(mitl("render " + q(no_map) + " --out " + q(dir_ / "o")), no_map, "map");
  const fs::path off_map =
      damaged("off.json", [](Json& j) { j["robots"]["R2"]["path"]["changes"][1] = Json::array({11, 99, 0}); });
  expect_bad(mitl("render " + q(off_map) + " --out " + q(dir_ / "o")), off_map,
             "robots.R2.path': at tick 11: (99,0) is outside");
  const fs::path bad_kind = damaged("kind.json", [](Json& j) { j["robots"]["R0"]["kind"] = 7; });
  expect_bad(mitl("render " + q(bad_kind) + " --out " + q(dir_ / "o")), bad_kind, "robots.R0.kind");
  const fs::path bad_mission = damaged("mission.json", [](Json& j) { j["robots"]["R3"]["mission"] = "F[1,2] R3@"; });
  expect_bad(mitl("render " + q(bad_mission) + " --out " + q(dir_ / "o")), bad_mission, "robots.R3.mission");

  expect_bad(mitl("render " + q(tr) + " --out " + q(dir_ / "o") + " --tick 999999"), tr, "--tick");
  EXPECT_FALSE(fs::exists(dir_ / "o")) << "bad input writes nothing";
}

}  // namespace
