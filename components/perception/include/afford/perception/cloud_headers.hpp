#pragma once
// Point cloud files checked before PCL reads them (issue 25): PCL's PCD reader crashed on negative
// or overflowing header counts and read past truncated data, its PLY reader asserted on element
// counts past 2^32, and trailing or corrupted payloads passed silently. Plain C++ (and PCL's LZF
// decoder), so that the libFuzzer targets (tests/fuzz) reach them without a file.
#include <cstdint>
#include <istream>
#include <string>

namespace afford::perception {

/// Checks a PCD file read from `in` (at its start; `file_size` its bytes): the header's fields
/// (x, y, z), counts (digits only, bounded), sizes, and a payload that holds exactly the points
/// (binary: their bytes, up to a page of PCL's padding after them; binary_compressed: an LZF block
/// that decodes to exactly their bytes; ascii: one line per point). Throws InputError naming
/// `name` and what is wrong.
void check_pcd_header(std::istream& in, const std::string& name, uintmax_t file_size);

/// Checks a PLY file read from `in` the same way: the format, known property types and element
/// counts that the payload can hold. Throws InputError naming `name`.
void check_ply_header(std::istream& in, const std::string& name, uintmax_t file_size);

}  // namespace afford::perception
