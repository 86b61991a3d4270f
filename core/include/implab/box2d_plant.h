// The Box2D plant: the arm as a Box2D 2.4 multibody, standing in for the paper's SimMechanics
// model; the analytic plant checks it (tests/core/box2d_plant_test.cpp).
//
// Bodies: a static base at the origin and two dynamic bodies whose origins are their point masses
// (the elbow and the end effector), mass 1 kg... as ArmParams says, centre (0, 0), joined by
// revolute joints with referenceAngle 0, so joint 1 reads θ1 and joint 2 reads θ2. Box2D needs a
// rotational inertia I > 0 on each body; we give I = 1e-6 kg·m², which adds the inertia
//   M' = M + [[2I, I], [I, I]]
// (body 1 turns at θ̇1, body 2 at θ̇1 + θ̇2); larger values change the physics visibly, smaller
// ones make Box2D's float solver produce NaN.
// Joint torques u map to body torques u1 − u2 on link 1 and u2 on link 2 (each joint acts on both
// bodies it joins). The environment's force enters as the force −f at the end effector, computed
// by the shared wall code (environment.h) at the state at the start of the step, so both plants see
// the same world. Integration is Box2D's: semi-implicit Euler in float, one Step per control step,
// no sleeping.
//
// With wall.rigid the wall is a static Box2D body instead, and the end effector a small circle
// fixture; the face is shifted by the circle's radius, so contact begins when the end-effector
// point reaches the wall's face. The sensed contact force is then Box2D's contact impulse of the
// last step divided by the step.
//
// This file and box2d_plant.cpp are the only ones that know Box2D; float and double meet here.
#pragma once

#include <memory>

#include "implab/plant.h"

namespace implab {

constexpr double kBox2DBodyInertia = 1e-6;      // I [kg·m²], see above
constexpr double kBox2DEffectorRadius = 0.002;  // rigid-wall contact circle [m]

class Box2DPlant final : public Plant {
 public:
  Box2DPlant(const ArmParams& arm, bool rigid_wall);
  ~Box2DPlant() override;
  PlantKind kind() const override { return PlantKind::kBox2D; }
  void setArm(const ArmParams& arm) override;
  void setEnvironment(const Environment& env) override;
  void reset(const JointState& s) override;
  JointState state() const override;
  void advance(const Eigen::Vector2d& u, const Environment& env, double h) override;
  EndEffectorForces sense(const Environment& env, const Eigen::Vector2d& x,
                          const Eigen::Vector2d& xd) const override;

 private:
  struct World;
  void rebuild(const JointState& s);

  ArmParams arm_;
  bool rigid_wall_;
  Environment env_;
  std::unique_ptr<World> world_;
  Eigen::Vector2d rigid_force_ = Eigen::Vector2d::Zero();  // f from the last step's impulses [N]
  bool rigid_touching_ = false;
};

// MODEL.md's mass matrix with the bodies' extra inertia: M + [[2I, I], [I, I]].
Eigen::Matrix2d box2dMassMatrix(const ArmParams& arm, const Eigen::Vector2d& q);

}  // namespace implab
