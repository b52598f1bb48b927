#include "mitl/experiment/hosts_file.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "model/yaml_reader.hpp"

namespace mitl {
namespace {

using detail::Field;
using detail::LoadFailure;
using detail::YamlSource;

constexpr int kMaxFlowNesting = 16;

// Dotted quad, each part 0..255 without leading zeros (so "010" is not octal to anyone).
std::optional<std::uint32_t> parse_ipv4(std::string_view s) {
  std::uint32_t out = 0;
  for (int part = 0; part < 4; ++part) {
    const auto dot = s.find('.');
    if ((part < 3) != (dot != std::string_view::npos)) return std::nullopt;
    const std::string_view p = s.substr(0, dot);
    if (p.empty() || p.size() > 3 || (p.size() > 1 && p.front() == '0')) return std::nullopt;
    unsigned v = 0;
    const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), v);
    if (ec != std::errc() || end != p.data() + p.size() || v > 255) return std::nullopt;
    out = (out << 8) | v;
    s = dot == std::string_view::npos ? std::string_view() : s.substr(dot + 1);
  }
  return out;
}

std::uint32_t mask_of(int prefix) { return prefix == 0 ? 0u : ~std::uint32_t{0} << (32 - prefix); }

class HostsParser {
 public:
  HostsParser(const YamlSource& src, const Scenario* roster) : src_(src), roster_(roster) {}

  HostsFile parse() {
    const YAML::Node doc = detail::load_single_document(src_, "hosts file", kMaxFlowNesting);
    const Field root{doc, "", "", doc.Mark().line >= 0 ? doc.Mark() : YAML::Mark()};
    const std::vector<Field> top =
        detail::read_map(src_, root, {"network", "subnet", "fastdds_profile", "cyclone_config", "hosts"});
    h_.file = src_.file();
    if (const Field* f = detail::find_entry(top, "network")) h_.network = detail::read_choice(src_, *f, {"netns"});
    read_subnet(require(top, "subnet"));
    if (const Field* f = detail::find_entry(top, "fastdds_profile")) h_.fastdds_profile = path(*f);
    if (const Field* f = detail::find_entry(top, "cyclone_config")) h_.cyclone_config = path(*f);
    const Field& hosts = require(top, "hosts");
    read_hosts(hosts);
    if (roster_) check_roster(hosts);
    return std::move(h_);
  }

 private:
  const Field& require(const std::vector<Field>& top, std::string_view key) {
    if (const Field* f = detail::find_entry(top, key)) return *f;
    throw LoadFailure{src_.diagnostic_at(1, 0, std::string(key), "missing required key '" + std::string(key) +
                                                                    "' in the hosts file")};
  }

  std::string path(const Field& f) {
    const std::string p = detail::read_string(src_, f);
    if (p.empty()) src_.fail(f, "must be the path of a file");
    return p;
  }

  void read_subnet(const Field& f) {
    const std::string s = detail::read_string(src_, f);
    const auto slash = s.find('/');
    const auto ip = parse_ipv4(std::string_view(s).substr(0, slash));
    int prefix = -1;
    if (slash != std::string::npos) {
      const std::string_view p = std::string_view(s).substr(slash + 1);
      const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), prefix);
      if (ec != std::errc() || end != p.data() + p.size() || p.empty()) prefix = -1;
    }
    if (!ip || prefix < 8 || prefix > 30)
      src_.fail(f, "must be an IPv4 subnet A.B.C.D/N with N from 8 to 30, got '" + s + "'");
    if ((*ip & ~mask_of(prefix)) != 0)
      src_.fail(f, "has host bits set: the network address of /" + std::to_string(prefix) + " is " +
                       format_ipv4(*ip & mask_of(prefix)));
    h_.subnet = *ip;
    h_.prefix = prefix;
  }

  void read_hosts(const Field& f) {
    const std::vector<Field> entries = detail::read_map(src_, f, {});
    if (entries.empty()) src_.fail(f, "must name at least one host");
    if (entries.size() > kMaxHosts) src_.fail(f, "at most " + std::to_string(kMaxHosts) + " hosts");
    const std::uint32_t size = ~mask_of(h_.prefix) + 1u;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Field& e = entries[i];
      if (!is_host_name(e.name))
        src_.fail_key(e, "'" + e.name + "' is not a valid host name (1 to 16 letters, digits, '_' or '-', starting "
                         "with a letter)");
      HostSpec host;
      host.name = e.name;
      host.line = e.key_mark.line + 1;
      const std::vector<Field> keys = detail::read_map(src_, e, {"address", "processes"});
      if (const Field* a = detail::find_entry(keys, "address")) {
        const std::string text = detail::read_string(src_, *a);
        const auto ip = parse_ipv4(text);
        if (!ip) src_.fail(*a, "must be an IPv4 address A.B.C.D, got '" + text + "'");
        if ((*ip & mask_of(h_.prefix)) != h_.subnet)
          src_.fail(*a, text + " is not on the subnet " + format_ipv4(h_.subnet) + "/" + std::to_string(h_.prefix));
        if (*ip == h_.subnet || *ip == (h_.subnet | ~mask_of(h_.prefix)))
          src_.fail(*a, text + " is the subnet's network or broadcast address");
        host.address = *ip;
      } else {
        if (i + 1 >= size - 1) src_.fail_key(e, "the subnet has no address left for this host: give an address");
        host.address = h_.subnet + static_cast<std::uint32_t>(i + 1);
      }
      for (const HostSpec& other : h_.hosts)
        if (other.address == host.address)
          src_.fail_key(e, "address " + format_ipv4(host.address) + " is already host " + other.name + "'s (line " +
                               std::to_string(other.line) + ")");
      read_processes(detail::require_entry(src_, keys, "processes", e), host);
      h_.hosts.push_back(std::move(host));
    }
  }

  void read_processes(const Field& f, HostSpec& host) {
    std::vector<Field> items;
    if (!f.is_null() && f.node.IsSequence()) {
      for (std::size_t i = 0; i < f.node.size(); ++i) {
        const YAML::Node item = f.node[i];
        items.push_back(Field{item, f.path + "[" + std::to_string(i) + "]", f.name,
                              item.Mark().line >= 0 ? item.Mark() : f.mark()});
      }
    } else if (!f.is_null() && f.node.IsScalar()) {
      items.push_back(f);
    } else {
      src_.fail(f, "must be a list of processes: world and robot names");
    }
    if (items.empty()) src_.fail(f, "a host must run at least one process (world or a robot)");
    for (const Field& item : items) {
      if (item.is_null() || !item.node.IsScalar()) src_.fail(item, "must be 'world' or a robot name");
      const std::string name = item.node.Scalar();
      if (name.empty()) src_.fail(item, "must be 'world' or a robot name");
      if (const HostSpec* other = h_.host_of(name); other != nullptr || owns(host, name)) {
        const HostSpec& first = other ? *other : host;
        src_.fail(item, name + " is placed twice: already on host " + first.name + " (line " +
                            std::to_string(line_of(first, name)) + ")");
      }
      if (roster_ && name != kWorldProcess && !roster_->robot(name))
        src_.fail(item, "no robot named '" + name + "' in scenario " + roster_->file + " (a process is 'world' or "
                            "a robot of the scenario)");
      const auto [line, column] = src_.content_start(item.mark());
      host.processes.push_back(name);
      host.process_lines.push_back(line);
      host.process_columns.push_back(column);
    }
  }

  static bool owns(const HostSpec& h, const std::string& name) {
    for (const auto& p : h.processes)
      if (p == name) return true;
    return false;
  }
  static int line_of(const HostSpec& h, const std::string& name) {
    for (std::size_t i = 0; i < h.processes.size(); ++i)
      if (h.processes[i] == name) return h.process_lines[i];
    return h.line;
  }

  void check_roster(const Field& hosts) {
    const std::string where = roster_->file.empty() ? std::string("the scenario") : "scenario " + roster_->file;
    if (roster_->robot(kWorldProcess))
      src_.fail_key(hosts, where + " has a robot named 'world', which a hosts file cannot tell from the world");
    if (!h_.host_of(kWorldProcess))
      src_.fail_key(hosts, "the world is on no host: put 'world' in the processes of one host");
    for (const RobotSpec& r : roster_->robots)
      if (!h_.host_of(r.name))
        src_.fail_key(hosts, "robot " + r.name + " of " + where + " is on no host (every robot runs on exactly one)");
  }

  const YamlSource& src_;
  const Scenario* roster_;
  HostsFile h_;
};

Diagnostic file_problem(const std::string& path, std::string message) {
  Diagnostic d;
  d.file = path;
  d.message = std::move(message);
  return d;
}

}  // namespace

bool is_host_name(std::string_view s) {
  if (s.empty() || s.size() > 16) return false;
  if (!((s.front() >= 'a' && s.front() <= 'z') || (s.front() >= 'A' && s.front() <= 'Z'))) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
      return false;
  return true;
}

const HostSpec* HostsFile::host(std::string_view name) const {
  for (const HostSpec& h : hosts)
    if (h.name == name) return &h;
  return nullptr;
}

const HostSpec* HostsFile::host_of(std::string_view process) const {
  for (const HostSpec& h : hosts)
    for (const std::string& p : h.processes)
      if (p == process) return &h;
  return nullptr;
}

std::string format_ipv4(std::uint32_t a) {
  return std::to_string(a >> 24) + "." + std::to_string((a >> 16) & 255) + "." + std::to_string((a >> 8) & 255) + "." +
         std::to_string(a & 255);
}

Result<HostsFile> parse_hosts_file(std::string_view yaml_text, std::string_view file, const Scenario* roster) {
  const YamlSource src(yaml_text, std::string(file));
  try {
    return HostsParser(src, roster).parse();
  } catch (const LoadFailure& f) {
    return Result<HostsFile>::failure(f.diagnostic);
  } catch (const YAML::Exception& e) {
    return Result<HostsFile>::failure(src.diagnostic(e.mark, "", std::string("cannot read YAML: ") + e.what()));
  }
}

Result<HostsFile> load_hosts_file(const std::string& path, const Scenario* roster) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Result<HostsFile>::failure(file_problem(path, std::string("cannot open hosts file: ") + std::strerror(errno)));
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return Result<HostsFile>::failure(file_problem(path, "cannot read hosts file"));
  auto parsed = parse_hosts_file(buf.str(), path, roster);
  if (!parsed) return parsed;
  HostsFile h = std::move(parsed).value();
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  for (std::string* p : {&h.fastdds_profile, &h.cyclone_config}) {
    if (p->empty()) continue;
    const std::filesystem::path f(*p);
    *p = (f.is_absolute() || dir.empty() ? f : dir / f).lexically_normal().string();
  }
  return h;
}

}  // namespace mitl
