// libFuzzer target (issue 25): reachability map files. Each input is read as it is and, so that
// the fuzzer gets past the checksum to the grid and the payload, once more with its last 8 bytes
// replaced by the right checksum. Refused with MapError, or loaded; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <afford/reachability/map.hpp>

namespace {

void load(const std::vector<uint8_t>& file) {
  try {
    const auto m = afford::reachability::ReachabilityMap::from_bytes(file, "fuzz.afrm");
    (void)m.filled();
  } catch (const afford::reachability::MapError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<uint8_t> file(data, data + size);
  load(file);
  if (size >= 8) {
    const uint64_t sum = afford::reachability::ReachabilityMap::checksum(file.data(), size - 8);
    std::memcpy(file.data() + size - 8, &sum, 8);
    load(file);
  }
  return 0;
}
