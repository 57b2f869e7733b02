#pragma once
// Quasi-static contact of the robot's hand with the scene (the verification pushes of Sec. 5,
// Fig. 11-12): a sphere probe at the hand's contact point against the scene's objects. Fixed
// objects resist like a stiff spring (the hand's and the surface's compliance, contact_stiffness);
// movable ones slide along the push against their spring up to their travel; hinged ones (a door
// wing) turn about their axis against their torsional spring up to their travel. The object's
// displacement is the one in equilibrium with the contact force for this probe position: it springs
// back when the hand leaves (no memory), which is what a push-and-retract needs. Being memoryless,
// a probe deeper than half an object's thickness (at rest) is taken for a push from the other
// side; the hand stops long before (20 kN/m: 200 N at 10 mm). No DDS here.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <afford/sim/scene.hpp>

namespace afford::sim {

struct ContactParams {
  /// Stiffness of the hand-surface contact (N/m): a padded palm against a rigid surface. 20 kN/m
  /// makes 20 N at 1 mm, as stiff as a position-controlled humanoid arm is at the wrist.
  double contact_stiffness_n_per_m = 20000.0;
  double probe_radius_m = 0.01;  ///< the rounded contact surface of the palm / fingertips
};

struct Contact {
  bool touching = false;
  std::string object;                             ///< the object touched ("" if none)
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();  ///< force of the object on the hand (N, world)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< contact point on the object's surface
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  ///< surface normal there (out of the object)
  double penetration_m = 0;                       ///< of the probe into the displaced surface
  /// Displacement of the object: m (movable) or rad (hinge); 0 for fixed objects.
  double displacement = 0;
  bool at_travel_limit = false;
};

class ContactSim {
 public:
  ContactSim(const Scene& scene, ContactParams params = {});
  /// The contact of a probe centred at p_W (the hand's contact point). Of several objects touched,
  /// the one with the largest force.
  Contact at(const Eigen::Vector3d& p_W) const;
  /// The wrench on a force-torque sensor at X_WS from a contact: [F; T] in the sensor frame
  /// (N, N m), torque about the sensor's origin.
  static Eigen::Matrix<double, 6, 1> wrench_at_sensor(const Contact& c,
                                                      const Eigen::Isometry3d& X_WS);

 private:
  Contact against(const Object& o, const Eigen::Vector3d& p_W) const;
  const Scene& scene_;
  ContactParams params_;
};

/// Signed distance from p_W to an object's surface (negative inside), and the outward normal.
double signed_distance(const Object& o, const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& p_W,
                       Eigen::Vector3d* n_W);

}  // namespace afford::sim
