#pragma once
// The scene as the whole-body IK sees it (issue 17): the perceived primitives as collision
// obstacles, and how deep a configuration's links reach into them or how far they stay away.
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include <afford/perception/segmentation.hpp>
#include <afford/robot/collision.hpp>

namespace afford::ik {

struct Obstacle {
  std::string name;          ///< "p3 plane", "p5 cylinder"
  int primitive = -1;        ///< Primitive::id
  robot::PlacedShape shape;  ///< in the stance frame
};

/// Plane obstacles are boxes this thick under the surface (m): far deeper than any penetration a
/// tolerance accepts, and thinner than a stair's 0.15-0.19 m rise, so that a tread's box does not
/// reach down past the riser below it.
constexpr double kPlaneObstacleThicknessM = 0.05;

/// A plane's outline is uncertain by about a centimetre at its edges (the hull of noisy inliers,
/// mixed pixels at depth edges): its obstacle box is inset by this much (m), or a sole standing on
/// a tread would collide with the top edge of the riser below it, seen a few millimetres too high.
constexpr double kOutlineInsetM = 0.01;

/// A frame's primitives as obstacles in the stance frame (X_SC: the camera in it): a plane as a box
/// under the bounding rectangle of its outline (inset by kOutlineInsetM), a cylinder as its
/// capsule.
std::vector<Obstacle> obstacles_of(const std::vector<perception::Primitive>& primitives,
                                   const Eigen::Isometry3d& X_SC);

/// Two perceptions of one surface lie this near each other (m) and their normals within
/// kSameSurfaceDeg: afford-memory fuses planes within 3 cm and 10 degrees (MemoryOptions), and a
/// fused outline can take in a neighbour a little further off: the swing door's wall took in the
/// locked wing 4 cm behind it, so that the palm on the wing lay inside the wall's box.
constexpr double kSameSurfaceM = 0.05;
constexpr double kSameSurfaceDeg = 10.0;

/// The plane obstacles (boxes of a primitive, as obstacles_of makes them) other than
/// `primitive`'s own that are a second perception of its surface: facing the same way within
/// kSameSurfaceDeg, their surfaces within kSameSurfaceM, their rectangles overlapping. Their
/// primitive ids; none when `primitive` has no plane obstacle.
std::vector<int> second_perceptions(const std::vector<Obstacle>& obstacles, int primitive);

/// Which link may touch what.
struct SceneRules {
  std::vector<int> unchecked_links;           ///< the stance soles: they stand where they stand
  std::vector<std::pair<int, int>> contacts;  ///< (link, primitive): an intended contact
  /// (link, primitive) not checked: a second perception of an intended contact's surface
  /// (second_perceptions), which the hand and the link that carries it touch as they touch it.
  std::vector<std::pair<int, int>> ignored;
  double collision_tolerance_m = 0.005;  ///< any other link may reach in this deep
  double contact_tolerance_m = 0.01;     ///< an intended contact this deep
};

/// A link and an obstacle, and a value between them.
struct ScenePair {
  double value_m = std::numeric_limits<double>::infinity();
  int link = -1;      ///< model link index
  int obstacle = -1;  ///< index into the obstacles
};

/// The deepest reach of a link into an obstacle beyond what the rules allow (value 0 when none).
ScenePair worst_penetration(const std::vector<robot::LinkShape>& shapes,
                            const std::vector<Obstacle>& obstacles, const SceneRules& rules);

/// The smallest signed distance of a link to an obstacle (m; negative: how deep it reaches in),
/// over the pairs the rules check, intended contacts left out (infinite without obstacles).
ScenePair smallest_clearance(const std::vector<robot::LinkShape>& shapes,
                             const std::vector<Obstacle>& obstacles, const SceneRules& rules);

/// The nearest link at or above `link` in the tree that has collision shapes (-1: none): the hand
/// or foot of a TCP frame.
int shaped_link(const robot::RobotModel& model, int link);

}  // namespace afford::ik
