#pragma once
// Ray casting against a Scene, and the ground truth of its surfaces (for tests of perception).
//
// Faces: box 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z; cylinder 0 lateral, 1 top cap (+z), 2 bottom cap;
// plane 0 (seen from either side).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/sim/scene.hpp>

namespace afford::sim {

struct Hit {
  double t = 0.0;                                 ///< ray parameter: p = o + t d
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  ///< unit surface normal facing the ray
  int object = -1;
  int face = -1;
};

/// Immutable acceleration data for one scene (object inverses, bounding spheres).
class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);
  /// Nearest hit with t in (0, t_max); d_W need not be unit (t then scales with it).
  bool cast(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W, double t_max, Hit* hit) const;

 private:
  struct Entry {
    Shape shape;
    Eigen::Matrix3d R_OW;
    Eigen::Vector3d p_OW;  // X_OW = X_WO^-1
    Eigen::Matrix3d R_WO;
    Eigen::Vector3d half;  // box/plane half extents; cylinder (r, r, length/2)
    Eigen::Vector3d centre_W;
    double bound_radius;
  };
  std::vector<Entry> entries_;
};

/// A planar face of an object in W: outward normal, centre, and its edge lengths.
struct PlanarFace {
  int object = -1;
  int face = -1;
  std::string name;     ///< "step_1/+z"
  Eigen::Vector3d n_W;  ///< outward unit normal (a plane object: its +z)
  Eigen::Vector3d p_W;  ///< face centre
  double area_m2 = 0.0;
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  ///< edge lengths (a cap: its diameter twice)
};
struct CylinderSurface {
  int object = -1;
  std::string name;
  Eigen::Vector3d p_W;     ///< centre of the axis segment
  Eigen::Vector3d axis_W;  ///< unit axis
  double radius = 0.0;
  double length = 0.0;
};

std::vector<PlanarFace> planar_faces(const Scene& scene);
std::vector<CylinderSurface> cylinder_surfaces(const Scene& scene);

}  // namespace afford::sim
