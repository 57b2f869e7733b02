#pragma once
// Figs. 8d and 9 of the paper: a map's quality projected onto the detected primitives, as the
// camera saw them. Every pixel of a primitive gets Eq. 5 at its surface point for one end effector
// (the best over its hypotheses on that primitive and their orientation sets Omega; a hand wrapped
// around a cylinder: the palm at that point of the surface); the best poses of Sec. 3.3 are marked
// at the pixels nearest to them.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <afford/affordances/hypotheses.hpp>
#include <afford/perception/cloud.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/reachability/map.hpp>

namespace afford::affordances {

struct QualityImage {
  uint32_t width = 0, height = 0;
  /// Per pixel, row-major: Eq. 5 in [0, 1] on a primitive with a hypothesis of the end effector;
  /// -1 on any other valid point; NaN where the camera saw nothing.
  std::vector<float> quality;
  std::vector<float> range_m;  ///< per pixel: the point's distance to the camera, NaN where none
  std::vector<uint32_t> best_pixels;  ///< pixel indices nearest to the hypotheses' best poses
};

/// Throws std::invalid_argument for an unorganized cloud, or labels of another size than it.
QualityImage project_quality(const perception::Cloud& cloud,
                             const perception::SegmentationResult& segmentation,
                             const std::vector<Hypothesis>& hypotheses,
                             const reachability::ReachabilityMap& map,
                             const std::string& end_effector, const Eigen::Isometry3d& X_SC);

/// The image as RGB, row-major, top row first: qualities on the blue-red ramp of the map slices
/// (scaled to [0, 1] over the image when `normalize`, as in Fig. 4), unreached points of rated
/// primitives light grey, other points darker grey by range, the best poses as white crosses.
std::vector<uint8_t> render(const QualityImage& image, bool normalize);

}  // namespace afford::affordances
