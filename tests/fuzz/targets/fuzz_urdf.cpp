// libFuzzer target (issue 25): the URDF loader (urdfdom's parser, then afford's model: depth and
// size bounds, axes, origins, inertials, the tree). Refused with ModelError, or a model whose
// forward kinematics at the zero posture is finite; anything else is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <afford/robot/kinematics.hpp>
#include <afford/robot/model.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = afford::robot::RobotModel::from_urdf_string(xml, "fuzz.urdf");
    afford::robot::RobotData d(model);
    afford::robot::forward_kinematics(model, d, Eigen::VectorXd::Zero(model.dof()));
    if (!std::isfinite(model.total_mass())) std::abort();  // garbage accepted
    for (int l = 0; l < static_cast<int>(d.p_BL.size()); ++l)
      if (!afford::robot::frame_pose(model, d, l).matrix().allFinite()) std::abort();
  } catch (const afford::robot::ModelError&) {
  }
  return 0;
}
