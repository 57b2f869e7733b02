#pragma once
// Self-collision of a robot on its collision shapes (boxes, spheres, cylinders as capsules).
//
// Every pair of links with shapes is checked except: links joined by a joint (adjacent, looking
// through links without shapes), and the description's allowed pairs. A bounding-sphere test
// rejects most pairs in a few nanoseconds; the rest get an exact convex intersection test (GJK).
// Cylinders are checked as the capsules that contain them (a conservative approximation, as
// Drake and MoveIt do for limbs).
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <afford/robot/description.hpp>
#include <afford/robot/kinematics.hpp>

namespace afford::robot {

/// A convex shape placed in the world, for intersection tests.
struct PlacedShape {
  CollisionShape::Kind kind;
  Eigen::Matrix3d R;  ///< orientation in the world
  Eigen::Vector3d p;  ///< centre in the world
  Eigen::Vector3d size;
};

/// Whether two convex shapes intersect, or with margin_m > 0 come within margin_m of each other
/// (GJK on their support functions, the margin as a sphere added to one of them).
bool intersect(const PlacedShape& a, const PlacedShape& b, double margin_m = 0.0);

/// The distance between two convex shapes (m), to tolerance_m; 0 when they intersect.
double distance(const PlacedShape& a, const PlacedShape& b, double tolerance_m = 1e-4);

/// The radius of a sphere about the shape's centre that holds it (a cheap first test).
double bounding_radius(const PlacedShape& s);

/// How deep a reaches into b (m): the largest d for which a meets b shrunk by d on every side (b's
/// points at least d inside its surface), to tolerance_m; 0 when they do not intersect. Shrinking a
/// box, sphere or capsule by d is exact (its half sizes or radius less d), so this is the depth of
/// a's deepest point below b's surface, found by bisection on intersect().
double penetration_depth(const PlacedShape& a, const PlacedShape& b, double tolerance_m = 1e-4);

/// A collision shape of a link, placed by forward kinematics.
struct LinkShape {
  int link;
  PlacedShape shape;
};
/// Every collision shape of the robot, after forward_kinematics, in the frame of its root pose.
std::vector<LinkShape> link_shapes(const RobotModel& model, const RobotData& data);

/// A shape of link L placed with the link at X_WL (cylinders stay cylinders: intersect() treats
/// them as their capsules).
PlacedShape place(const CollisionShape& shape, const Eigen::Isometry3d& X_WL);

/// The limb a link belongs to: it and its ancestors up to (not including) the first link with more
/// than one child (the chest for an arm, the pelvis for a leg), and the links below it.
std::vector<int> limb_of(const RobotModel& model, int link);

class SelfCollision {
 public:
  SelfCollision(const RobotModel& model, const RobotDescription& description);
  /// Pairs of links that are checked.
  const std::vector<std::pair<int, int>>& checked_pairs() const { return pairs_; }
  /// After forward_kinematics: true if any checked pair collides; `first` gets that pair.
  bool in_collision(const RobotModel& model, const RobotData& data,
                    std::pair<int, int>* first = nullptr) const;
  /// After forward_kinematics: the smallest distance (m) of the checked pairs between a link of
  /// `limb` and a link outside it (ref. 19's self-distance: the arm to the rest of the body), at
  /// most cutoff_m (pairs whose bounding spheres are farther apart are not computed).
  double limb_distance(const RobotModel& model, const RobotData& data, const std::vector<int>& limb,
                       double cutoff_m) const;

 private:
  struct Shape {
    int link;
    CollisionShape shape;
    Eigen::Vector3d center_L;  ///< bounding sphere centre in the link frame
    double radius;             ///< bounding sphere radius
  };
  std::vector<Shape> shapes_;
  std::vector<std::vector<int>> shapes_of_link_;
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace afford::robot
