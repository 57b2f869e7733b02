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

/// Whether two convex shapes intersect (GJK on their support functions).
bool intersect(const PlacedShape& a, const PlacedShape& b);

class SelfCollision {
 public:
  SelfCollision(const RobotModel& model, const RobotDescription& description);
  /// Pairs of links that are checked.
  const std::vector<std::pair<int, int>>& checked_pairs() const { return pairs_; }
  /// After forward_kinematics: true if any checked pair collides; `first` gets that pair.
  bool in_collision(const RobotModel& model, const RobotData& data,
                    std::pair<int, int>* first = nullptr) const;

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
