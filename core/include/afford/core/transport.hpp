#pragma once
// Which transports a node uses. The default keeps all DDS traffic on this machine: shared memory,
// plus UDPv4 bound to the loopback interface only (Fast DDS's own default multicasts discovery out
// of every interface). Multi-host deployments opt in by naming interfaces and peers (a scenario
// sets them through the environment variables below).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace afford {

/// Reads an environment variable: nullptr when unset. Empty: the process environment (getenv). A
/// launcher passes the environment its components will have, without changing its own.
using EnvLookup = std::function<const char*(const char* name)>;

struct TransportOptions {
  bool shm = true;  ///< shared memory between processes of one host
  bool udp = true;  ///< UDPv4 (needed for other hosts and for other DDS vendors)
  /// Interfaces (IPv4 addresses) UDP may use. The default is loopback only.
  std::vector<std::string> interfaces{"127.0.0.1"};
  /// Unicast discovery peers ("10.0.0.2" or "10.0.0.2:7412"); empty: multicast on the interfaces.
  std::vector<std::string> peers;
  /// Shared-memory segment per participant. A 640x480 RGB cloud is about 4.6 MB; the segment holds
  /// several in flight (Fast DDS's 512 KiB default makes a 1 MiB round trip 10x slower: see
  /// docs/performance.md).
  uint32_t shm_segment_bytes = 64u << 20;
  /// UDP socket buffers; 4 MiB is the kernel's default maximum (net.core.rmem_max) here.
  uint32_t udp_buffer_bytes = 4u << 20;

  /// What one participant takes in /dev/shm: its segment and about 1 MiB of ports.
  uint64_t shm_room_bytes() const { return uint64_t{shm_segment_bytes} + (1u << 20); }

  /// The defaults overridden by AFFORD_TRANSPORT ("shm,udp", "udp", "shm"), AFFORD_INTERFACES
  /// (comma-separated addresses), AFFORD_PEERS (comma-separated) and AFFORD_SHM_SEGMENT_MB.
  /// Throws std::invalid_argument naming the variable on a malformed value.
  static TransportOptions from_environment(const EnvLookup& env = {});
};

/// Domain id from AFFORD_DOMAIN (default 0); throws std::invalid_argument unless 0..232.
int domain_id_from_environment(const EnvLookup& env = {});

}  // namespace afford
