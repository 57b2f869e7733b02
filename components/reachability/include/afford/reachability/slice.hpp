#pragma once
// Heat-map slices through a map (like Fig. 3/4 of the paper): the best quality per position cell
// of a horizontal (or vertical) plane, over all orientations or over an orientation set.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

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

/// What a person needs to read a slice (Fig. 3/4): a title, the two in-plane axes in metres, the
/// stance frame's origin where it lies in the plane.
struct SliceAnnotation {
  std::string title;
  std::string u_label, v_label;  ///< "x (m)", "y (m)"
  double u_min_m = 0, u_max_m = 1, v_min_m = 0, v_max_m = 1;
  std::optional<std::pair<double, double>> origin_uv_m;  ///< S's origin (u, v), if in the plane
  /// The robot's footprint seen along the normal: each sole's outline in (u, v), closed (a
  /// vertical slice sees a sole as a segment on the floor).
  std::vector<std::vector<std::pair<double, double>>> footprint_uv_m;
  std::string colour_label = "quality";
};

/// The slice framed as a figure: the title above, metre ticks on both axes, the origin marked by
/// a black cross, the soles' outlines in black, and a colour bar of the quality ramp (0 to 1,
/// grey: unreached) on the right.
SliceImage annotated(const SliceImage& image, const SliceAnnotation& a);

/// The annotation of a slice of `map` at `value` along `normal` (the axes' extents from its grid;
/// S's origin when the plane holds it), titled `title`.
SliceAnnotation annotation_of(const ReachabilityMap& map, char normal, double value,
                              std::string title);

/// The soles' outlines (each sole's contact points in S, e.g. robot::Stance's) seen along
/// `normal`, in the slice's (u, v) axes: their convex hull, or on a vertical slice the segment
/// they cover on the floor.
std::vector<std::vector<std::pair<double, double>>> footprint_uv(
    const std::vector<std::vector<Eigen::Vector3d>>& soles_contacts_S, char normal);

/// Writes the image as PNG (files::write_atomically); throws files::FileError naming the file.
void write_png(const std::string& path, const SliceImage& image);

}  // namespace afford::reachability
