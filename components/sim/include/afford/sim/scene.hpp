#pragma once
// A scene for simulation: rigid objects (boxes, cylinders, thin planes) in the world frame W
// (z up, metres), with the physical properties that verification (Sec. 5) pushes against, and
// named camera viewpoints. Read from YAML (docs/perception.md has the format):
//
//   name: staircase
//   description: ...
//   gravity: [0, 0, -9.81]                 # m/s^2 in W (optional, this is the default)
//   objects:
//     - name: step_1
//       shape: box                         # box | cylinder | plane
//       size: [0.3, 1.0, 0.17]             # box: edges along its x, y, z (m); plane: x, y (z
//       ignored) radius: 0.02                       # cylinder (its axis is the object's z)
//       length: 2.0                        # cylinder
//       position: [1.0, 0, 0.085]          # p_WO: object centre in W (m)
//       rpy_deg: [0, 0, 0]                 # R_WO as roll, pitch, yaw (URDF order: R = Rz Ry Rx),
//       degrees physics: {kind: fixed}             # fixed | movable | hinge, see Physics
//   cameras:
//     - {name: front_2m, position: [-1, 0, 1.5], look_at: [1, 0, 0.3]}
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afford::sim {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Shape { box, cylinder, plane };
const char* to_string(Shape s);

/// How an object answers a push (used by the contact simulation of verification).
struct Physics {
  enum class Kind {
    fixed,    ///< does not move (walls, floors, a locked door wing)
    movable,  ///< moves along the push against a linear spring, up to max_travel_m
    hinge     ///< rotates about a hinge axis against a torsional spring, up to max_travel (rad)
  } kind = Kind::fixed;
  double stiffness = 0.0;   ///< movable: N/m; hinge: N m/rad (0: no resistance)
  double max_travel = 0.0;  ///< movable: m; hinge: rad (0: unlimited)
  double mass_kg = 0.0;     ///< informative (0: unknown)
  Eigen::Vector3d hinge_point_O =
      Eigen::Vector3d::Zero();  ///< a point on the hinge axis, object frame (m)
  Eigen::Vector3d hinge_axis_O = Eigen::Vector3d::UnitZ();  ///< unit hinge axis, object frame
};
const char* to_string(Physics::Kind k);

struct Object {
  std::string name;
  Shape shape = Shape::box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full edges; plane: x, y edges (m)
  double radius = 0.0;                             ///< cylinder (m)
  double length = 0.0;                             ///< cylinder, along the object's z (m)
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Physics physics;
  int line = 0;  ///< line in the scene file (for messages)
};

/// A named camera viewpoint: X_WC of the camera's optical frame (x right, y down, z forward).
struct CameraView {
  std::string name;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// The optical frame of a camera at p_WC looking at p_WT, with the image's "up" as close to +z_W as
/// possible. Throws SceneError when the target is the position or straight above/below it.
Eigen::Isometry3d look_at(const Eigen::Vector3d& p_WC, const Eigen::Vector3d& p_WT);

struct Scene {
  std::string name;
  std::string description;
  std::string source;                          ///< file it was read from
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};  ///< m/s^2
  std::vector<Object> objects;
  std::vector<CameraView> cameras;

  /// Reads a scene file; throws SceneError naming the file and line of the first problem.
  static Scene load(const std::string& path);
  /// Parses YAML text; `source` names it in messages.
  static Scene parse(const std::string& yaml_text, const std::string& source);

  const Object& object(const std::string& name) const;
  const CameraView& camera(const std::string& name) const;
};

}  // namespace afford::sim
