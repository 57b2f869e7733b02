#pragma once
// Reading and writing point cloud files (PCD of any version and encoding: ascii, binary,
// binary_compressed; PLY). Implemented with PCL; PCL types stay inside.
#include <string>

#include <afford/perception/cloud.hpp>

namespace afford::perception {

/// Loads x, y, z of a .pcd or .ply file (other fields are ignored). (0, 0, 0) points become NaN.
/// Throws InputError naming the file and the problem (missing, not a PCD/PLY, truncated, no x/y/z,
/// no points).
Cloud load_cloud(const std::string& path);

/// Writes a binary_compressed PCD (organized clouds keep their width and height); atomic
/// (files::write_atomically: never over a device, FIFO or link; throws files::FileError).
void save_pcd(const Cloud& cloud, const std::string& path);

}  // namespace afford::perception
