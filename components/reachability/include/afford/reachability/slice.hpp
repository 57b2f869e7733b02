#pragma once
// Heat-map slices through a map (like Fig. 3/4 of the paper): the best quality per position cell
// of a horizontal (or vertical) plane, over all orientations or over an orientation set.
#include <string>
#include <vector>

#include <afford/reachability/query.hpp>

namespace afford::reachability {

/// The colour of a quality in [0, 1] on a jet-like ramp: blue (0) - cyan - green - yellow - red
/// (1).
void quality_color(double q, uint8_t* rgb);

struct SliceImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;      ///< row-major, top row first
  std::vector<double> quality;   ///< per position cell of the slice, row-major like the image
  int cells_u = 0, cells_v = 0;  ///< slice size in cells
};

/// A slice at coordinate `value` (m) of axis `normal` ('x', 'y' or 'z'); pixels are `scale` per
/// cell. Unreached cells are light grey; qualities run blue (low) - green - yellow - red (1).
/// `set` = nullptr: the best over every orientation. Throws std::invalid_argument when the plane is
/// outside the map.
SliceImage render_slice(const ReachabilityMap& map, char normal, double value,
                        const OrientationSet* set, int scale);

/// Fig. 4's "scaled to the full range of [0, 1]": the slice's qualities divided by their maximum,
/// and recoloured.
void normalize(SliceImage& image);

/// Writes the image as PNG (files::write_atomically); throws files::FileError naming the file.
void write_png(const std::string& path, const SliceImage& image);

}  // namespace afford::reachability
