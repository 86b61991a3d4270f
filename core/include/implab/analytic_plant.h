// The analytic plant: MODEL.md's equations integrated by classical RK4 in double, fixed step.
//   θ̈ = M⁻¹ (u − Jᵀ f(X, Ẋ) − C − G),  f re-evaluated at each of the four stages.
#pragma once

#include "implab/plant.h"

namespace implab {

class AnalyticPlant final : public Plant {
 public:
  explicit AnalyticPlant(const ArmParams& arm) : arm_(arm) {}
  PlantKind kind() const override { return PlantKind::kAnalytic; }
  void setArm(const ArmParams& arm) override { arm_ = arm; }
  void reset(const JointState& s) override { s_ = s; }
  JointState state() const override { return s_; }
  void advance(const Eigen::Vector2d& u, const Environment& env, double h) override;
  void advanceFrom(const Eigen::Vector2d& u, const Environment& env, double h,
                   const StepStart& start) override;
  StepWork lastStepWork() const override { return work_; }

 private:
  ArmParams arm_;
  JointState s_;
  StepWork work_;  // RK4 quadrature of the stage powers of the last step (energy.h)
};

// θ̈ of MODEL.md's dynamics for state s, torques u and surroundings env [rad/s²].
Eigen::Vector2d forwardDynamics(const ArmParams& arm, const JointState& s, const Eigen::Vector2d& u,
                                const Environment& env);
// The same with the trigonometry of s.q already at hand.
Eigen::Vector2d forwardDynamics(const ArmParams& arm, const ArmTrig& t, const Eigen::Vector2d& qd,
                                const Eigen::Vector2d& u, const Environment& env);

// The first stage of AnalyticPlant's step from a state the caller has evaluated: trigonometry t of
// θ, joint speeds qd, end-effector velocity xd = J(θ) qd, torques u and the forces sensed there
// (`wall` their wall). Equal, bit for bit, to what advance() computes for itself.
StepStart analyticStepStart(const ArmParams& arm, const ArmTrig& t, const Eigen::Vector2d& qd,
                            const Eigen::Vector2d& xd, const Eigen::Vector2d& u,
                            const EndEffectorForces& forces, const WallParams& wall);

}  // namespace implab
