#include "implab/plant.h"

#include <string>

namespace implab {

const char* plantKindName(PlantKind k) { return k == PlantKind::kBox2D ? "box2d" : "analytic"; }

bool parsePlantKind(const std::string& name, PlantKind* out) {
  if (name == "analytic") *out = PlantKind::kAnalytic;
  else if (name == "box2d") *out = PlantKind::kBox2D;
  else return false;
  return true;
}

EndEffectorForces Plant::sense(const Environment& env) const {
  const JointState s = state();
  const ArmTrig t = ArmTrig::of(s.q);
  return endEffectorForces(env, forwardKinematics(arm(), t), jacobian(arm(), t) * s.qd);
}

}  // namespace implab
