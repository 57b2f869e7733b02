// libFuzzer target (issue 25): PCD and PLY headers checked before PCL reads a file. Any input
// either passes or is refused with InputError; any other exception, a crash or a sanitizer report
// is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include <afford/perception/cloud.hpp>
#include <afford/perception/cloud_headers.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  for (const auto check :
       {afford::perception::check_pcd_header, afford::perception::check_ply_header}) {
    std::istringstream in(bytes);
    try {
      check(in, "fuzz", size);
    } catch (const afford::perception::InputError&) {
    }
  }
  return 0;
}
