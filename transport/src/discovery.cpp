#include "mitl/transport/discovery.hpp"

#include <arpa/inet.h>

#include <cctype>
#include <charconv>

namespace mitl::transport {

std::string to_string(Discovery d) {
  switch (d) {
    case Discovery::Server: return "server";
    case Discovery::Peers: return "peers";
    default: return "simple";
  }
}

std::optional<Discovery> parse_discovery(std::string_view name) {
  if (name == "simple") return Discovery::Simple;
  if (name == "server") return Discovery::Server;
  if (name == "peers") return Discovery::Peers;
  return std::nullopt;
}

std::string default_discovery_address(Discovery d) {
  switch (d) {
    case Discovery::Server: return "127.0.0.1:11811";
    case Discovery::Peers: return "127.0.0.1";
    default: return "";
  }
}

namespace {

bool is_ipv4(const std::string& host) {
  in_addr a{};
  return ::inet_pton(AF_INET, host.c_str(), &a) == 1;
}

/// A host name Cyclone can resolve and that is safe inside an XML attribute.
bool is_host_name(const std::string& host) {
  if (host.empty() || host.size() > 253 || host.front() == '-' || host.front() == '.') return false;
  for (const char c : host)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') return false;
  return true;
}

}  // namespace

std::optional<DiscoveryAddress> parse_discovery_address(Discovery d, const std::string& address, std::string& error) {
  if (d == Discovery::Simple) {
    if (address.empty()) return DiscoveryAddress{};
    error = "simple discovery takes no address (it is multicast); the address '" + address + "' would be ignored";
    return std::nullopt;
  }
  const std::string text = address.empty() ? default_discovery_address(d) : address;
  if (d == Discovery::Peers) {
    if (text.find(':') != std::string::npos) {
      error = "peers discovery: give the world's host alone, not '" + text +
              "': the port is the world's participant index 0 on the domain (7400 + 250 domain + 10)";
      return std::nullopt;
    }
    if (!is_ipv4(text) && !is_host_name(text)) {
      error = "peers discovery: '" + text + "' is neither an IPv4 address nor a host name";
      return std::nullopt;
    }
    return DiscoveryAddress{text, 0};
  }
  const auto colon = text.rfind(':');
  const std::string host = colon == std::string::npos ? text : text.substr(0, colon);
  const std::string port_text = colon == std::string::npos ? "" : text.substr(colon + 1);
  int port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (colon == std::string::npos || ec != std::errc() || end != port_text.data() + port_text.size() || port < 1 ||
      port > 65535 || !is_ipv4(host)) {
    error = "server discovery: '" + text + "' is not A.B.C.D:PORT (an IPv4 address and a UDP port 1..65535)";
    return std::nullopt;
  }
  return DiscoveryAddress{host, port};
}

std::string discovery_error(Vendor vendor, Discovery d, const std::string& address, bool secure) {
  if (d == Discovery::Server && vendor != Vendor::FastDds) {
    return "--discovery server is the Fast DDS Discovery Server, which Cyclone DDS does not speak; use --discovery "
           "peers (static unicast peers) for Cyclone";
  }
  if (d == Discovery::Peers && vendor != Vendor::Cyclone) {
    return "--discovery peers is Cyclone DDS's static peer list; use --discovery server (the Fast DDS Discovery "
           "Server) for Fast DDS";
  }
  if (d == Discovery::Server && secure) {
    return "--discovery server with --security: DDS Security is not supported with the discovery server (tried: no "
           "agent ever joined the world); use simple discovery";
  }
  std::string error;
  if (!parse_discovery_address(d, address, error)) return error;
  return {};
}

}  // namespace mitl::transport
