// Tests of hosts files (core/include/mitl/experiment/hosts_file.hpp): the model, the parser and
// its diagnostics (file, line, key), and the check against a scenario's roster.
#include "mitl/experiment/hosts_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using mitl::HostsFile;
using mitl::parse_hosts_file;

const std::string kSource = MITL_SOURCE_DIR;

mitl::Scenario case_study() {
  auto sc = mitl::load_scenario_file(kSource + "/deploy/scenarios/paper_case_study.yaml");
  EXPECT_TRUE(sc.ok());
  return std::move(sc).value();
}

const std::string kGood = R"(network: netns
subnet: 10.77.0.0/24
fastdds_profile: ../dds/udp_only.xml
hosts:
  a: {address: 10.77.0.1, processes: [world]}
  b:
    address: 10.77.0.9
    processes: [R0, R1]
  c:
    processes: [R2, R3, R4]
)";

TEST(HostsFile, ParsesEveryKeyWithDefaults) {
  const mitl::Scenario sc = case_study();
  auto h = parse_hosts_file(kGood, "h.yaml", &sc);
  ASSERT_TRUE(h.ok()) << h.error().format();
  EXPECT_EQ(h->network, "netns");
  EXPECT_EQ(mitl::format_ipv4(h->subnet), "10.77.0.0");
  EXPECT_EQ(h->prefix, 24);
  EXPECT_EQ(h->fastdds_profile, "../dds/udp_only.xml");  // as written by the parser
  EXPECT_EQ(h->cyclone_config, "");
  ASSERT_EQ(h->hosts.size(), 3u);
  EXPECT_EQ(h->hosts[0].name, "a");  // file order
  EXPECT_EQ(mitl::format_ipv4(h->hosts[1].address), "10.77.0.9");
  EXPECT_EQ(mitl::format_ipv4(h->hosts[2].address), "10.77.0.3");  // default: index + 1
  EXPECT_EQ(h->hosts[2].processes, (std::vector<std::string>{"R2", "R3", "R4"}));
  EXPECT_EQ(h->hosts[1].line, 6);
  EXPECT_EQ(h->host_of("world")->name, "a");
  EXPECT_EQ(h->host_of("R3")->name, "c");
  EXPECT_EQ(h->host_of("R9"), nullptr);
  EXPECT_EQ(h->host("b")->processes.size(), 2u);
  EXPECT_EQ(h->host("d"), nullptr);
  // Without a roster only the file itself is checked.
  EXPECT_TRUE(parse_hosts_file("subnet: 10.0.0.0/8\nhosts: {x: {processes: [R7]}}\n", "h.yaml").ok());
}

TEST(HostsFile, HostNames) {
  EXPECT_TRUE(mitl::is_host_name("a"));
  EXPECT_TRUE(mitl::is_host_name("rack-2_left"));
  EXPECT_FALSE(mitl::is_host_name(""));
  EXPECT_FALSE(mitl::is_host_name("2a"));
  EXPECT_FALSE(mitl::is_host_name("a.b"));
  EXPECT_FALSE(mitl::is_host_name("a@b"));
  EXPECT_FALSE(mitl::is_host_name("abcdefghijklmnopq"));  // 17 characters
}

struct BadHosts {
  const char* name;
  std::string text;
  bool roster;  // checked against the case study's roster
  int line;
  std::string key;
  std::string message_part;
};

void PrintTo(const BadHosts& b, std::ostream* os) { *os << b.name; }

class BadHostsFile : public ::testing::TestWithParam<BadHosts> {};

TEST_P(BadHostsFile, NamesLineAndKey) {
  const BadHosts& b = GetParam();
  const mitl::Scenario sc = case_study();
  auto h = parse_hosts_file(b.text, "bad.yaml", b.roster ? &sc : nullptr);
  ASSERT_FALSE(h.ok()) << b.name;
  const mitl::Diagnostic& d = h.error();
  EXPECT_EQ(d.file, "bad.yaml");
  EXPECT_EQ(d.line, b.line) << d.format();
  EXPECT_EQ(d.key, b.key) << d.format();
  EXPECT_NE(d.message.find(b.message_part), std::string::npos) << d.format();
  EXPECT_NE(d.format().find("bad.yaml:" + std::to_string(b.line)), std::string::npos) << d.format();
}

const std::string kNet = "subnet: 10.77.0.0/24\n";  // line 1
const std::string kAll = "hosts:\n  a: {processes: [world, R0, R1, R2, R3, R4]}\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadHostsFile,
    ::testing::Values(
        BadHosts{"unknown_key", kNet + kAll + "netwrk: netns\n", false, 4, "netwrk", "unknown key 'netwrk'"},
        BadHosts{"missing_subnet", kAll, false, 1, "subnet", "missing required key 'subnet'"},
        BadHosts{"missing_hosts", kNet, false, 1, "hosts", "missing required key 'hosts'"},
        BadHosts{"bad_network", kNet + "network: docker\n" + kAll, false, 2, "network", "must be one of netns"},
        BadHosts{"subnet_not_cidr", "subnet: 10.77.0.0\n" + kAll, false, 1, "subnet", "A.B.C.D/N"},
        BadHosts{"subnet_prefix", "subnet: 10.77.0.0/31\n" + kAll, false, 1, "subnet", "from 8 to 30"},
        BadHosts{"subnet_octet", "subnet: 10.277.0.0/24\n" + kAll, false, 1, "subnet", "A.B.C.D/N"},
        BadHosts{"subnet_host_bits", "subnet: 10.77.0.5/24\n" + kAll, false, 1, "subnet", "host bits set"},
        BadHosts{"bad_host_name", kNet + "hosts:\n  1a: {processes: [world]}\n", false, 3, "hosts.1a",
                 "not a valid host name"},
        BadHosts{"unknown_host_key", kNet + "hosts:\n  a: {processes: [world], cpu: 2}\n", false, 3, "hosts.a.cpu",
                 "unknown key 'cpu'"},
        BadHosts{"missing_processes", kNet + "hosts:\n  a: {address: 10.77.0.1}\n", false, 3, "hosts.a.processes",
                 "missing"},
        BadHosts{"empty_processes", kNet + "hosts:\n  a: {processes: []}\n", false, 3, "hosts.a.processes",
                 "at least one process"},
        BadHosts{"address_off_subnet", kNet + "hosts:\n  a: {address: 10.78.0.1, processes: [world]}\n", false, 3,
                 "hosts.a.address", "not on the subnet"},
        BadHosts{"address_broadcast", kNet + "hosts:\n  a: {address: 10.77.0.255, processes: [world]}\n", false, 3,
                 "hosts.a.address", "broadcast"},
        BadHosts{"address_twice",
                 kNet + "hosts:\n  a: {address: 10.77.0.2, processes: [world]}\n  b: {processes: [R0]}\n", false, 4,
                 "hosts.b", "already host a's"},
        BadHosts{"placed_twice", kNet + "hosts:\n  a: {processes: [world, R1]}\n  b:\n    processes:\n      - R0\n      - R1\n",
                 false, 7, "hosts.b.processes[1]", "R1 is placed twice: already on host a (line 3)"},
        BadHosts{"placed_twice_on_one_host", kNet + "hosts:\n  a: {processes: [world, world]}\n", false, 3,
                 "hosts.a.processes[1]", "placed twice"},
        BadHosts{"not_a_robot", kNet + "hosts:\n  a: {processes: [world, R0, R1, R2, R3, R4, R9]}\n", true, 3,
                 "hosts.a.processes[6]", "no robot named 'R9'"},
        BadHosts{"robot_on_no_host", kNet + "hosts:\n  a: {processes: [world, R0, R1, R2, R4]}\n", true, 2, "hosts",
                 "robot R3 of scenario"},
        BadHosts{"world_on_no_host", kNet + "hosts:\n  a: {processes: [R0, R1, R2, R3, R4]}\n", true, 2, "hosts",
                 "the world is on no host"},
        BadHosts{"yaml_syntax", kNet + "hosts: [a\n", false, 3, "", "YAML syntax error"},
        BadHosts{"two_documents", kNet + kAll + "---\nsubnet: 10.0.0.0/8\n", false, 4, "", "exactly one YAML document"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(HostsFile, LoadResolvesPathsAgainstTheFile) {
  char tmpl[] = "/tmp/mitl-hosts-XXXXXX";
  const fs::path dir = ::mkdtemp(tmpl);
  fs::create_directories(dir / "hosts");
  std::ofstream(dir / "hosts" / "h.yaml") << kGood + "cyclone_config: /abs/c.xml\n";
  const mitl::Scenario sc = case_study();
  auto h = mitl::load_hosts_file((dir / "hosts" / "h.yaml").string(), &sc);
  ASSERT_TRUE(h.ok()) << h.error().format();
  EXPECT_EQ(h->fastdds_profile, (dir / "dds" / "udp_only.xml").string());
  EXPECT_EQ(h->cyclone_config, "/abs/c.xml");
  auto none = mitl::load_hosts_file((dir / "absent.yaml").string());
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("cannot open hosts file"), std::string::npos);
  fs::remove_all(dir);
}

TEST(HostsFile, ShippedExampleFitsTheCaseStudy) {
  const mitl::Scenario sc = case_study();
  auto h = mitl::load_hosts_file(kSource + "/deploy/hosts/three_hosts.yaml", &sc);
  ASSERT_TRUE(h.ok()) << h.error().format();
  EXPECT_EQ(h->hosts.size(), 3u);
  EXPECT_EQ(h->host_of("world")->name, "a");
  EXPECT_TRUE(fs::is_regular_file(h->fastdds_profile)) << h->fastdds_profile;
  EXPECT_TRUE(fs::is_regular_file(h->cyclone_config)) << h->cyclone_config;
}

}  // namespace
