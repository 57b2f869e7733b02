#include <afford/core/transport.hpp>

#include <arpa/inet.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace afford {
namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

void check_ipv4(const std::string& var, const std::string& addr) {
  in_addr a{};
  if (inet_pton(AF_INET, addr.c_str(), &a) != 1) {
    throw std::invalid_argument(fmt::format("{}: '{}' is not an IPv4 address", var, addr));
  }
}

const char* lookup(const EnvLookup& env, const char* name) {
  return env ? env(name) : std::getenv(name);
}

}  // namespace

TransportOptions TransportOptions::from_environment(const EnvLookup& env) {
  TransportOptions t;
  if (const char* v = lookup(env, "AFFORD_TRANSPORT")) {
    t.shm = t.udp = false;
    for (const auto& item : split_list(v)) {
      if (item == "shm") {
        t.shm = true;
      } else if (item == "udp") {
        t.udp = true;
      } else {
        throw std::invalid_argument(fmt::format(
            "AFFORD_TRANSPORT: unknown transport '{}' (expected shm, udp or shm,udp)", item));
      }
    }
    if (!t.shm && !t.udp) throw std::invalid_argument("AFFORD_TRANSPORT: no transport given");
  }
  if (const char* v = lookup(env, "AFFORD_INTERFACES")) {
    t.interfaces = split_list(v);
    for (const auto& a : t.interfaces) check_ipv4("AFFORD_INTERFACES", a);
    if (t.interfaces.empty()) throw std::invalid_argument("AFFORD_INTERFACES: no interface given");
  }
  if (const char* v = lookup(env, "AFFORD_PEERS")) {
    t.peers = split_list(v);
    for (const auto& p : t.peers) {
      const auto colon = p.find(':');
      check_ipv4("AFFORD_PEERS", p.substr(0, colon));
      if (colon != std::string::npos) {
        const std::string port = p.substr(colon + 1);
        char* end = nullptr;
        const long n = std::strtol(port.c_str(), &end, 10);
        if (port.empty() || *end != '\0' || n <= 0 || n > 65535) {
          throw std::invalid_argument(fmt::format("AFFORD_PEERS: '{}' has a bad port", p));
        }
      }
    }
  }
  if (const char* v = lookup(env, "AFFORD_SHM_SEGMENT_MB")) {
    char* end = nullptr;
    const long mb = std::strtol(v, &end, 10);
    if (*v == '\0' || *end != '\0' || mb < 1 || mb > 1024) {
      throw std::invalid_argument(
          fmt::format("AFFORD_SHM_SEGMENT_MB: '{}' is not a size in 1..1024", v));
    }
    t.shm_segment_bytes = static_cast<uint32_t>(mb) << 20;
  }
  return t;
}

int domain_id_from_environment(const EnvLookup& env) {
  const char* v = lookup(env, "AFFORD_DOMAIN");
  if (v == nullptr || *v == '\0') return 0;
  char* end = nullptr;
  const long d = std::strtol(v, &end, 10);
  if (*end != '\0' || d < 0 || d > 232) {
    throw std::invalid_argument(fmt::format("AFFORD_DOMAIN: '{}' is not a domain id in 0..232", v));
  }
  return static_cast<int>(d);
}

}  // namespace afford
