// The plant: the arm's joint dynamics with its surroundings (core/MODEL.md, "The arm"):
//   M(θ) θ̈ + C(θ, θ̇) + G(θ) = u − Jᵀ(θ) f(X, Ẋ)
// Inputs: joint torques u [N·m], held constant over the step, and the Environment whose forces f
// are evaluated by the plant itself, at every stage of its integrator. Output: the joint state.
#pragma once

#include <memory>
#include <string>

#include "implab/arm_model.h"
#include "implab/energy.h"
#include "implab/environment.h"

namespace implab {

enum class PlantKind { kAnalytic, kBox2D };
const char* plantKindName(PlantKind k);
bool parsePlantKind(const std::string& name, PlantKind* out);

// What the simulator has already evaluated at a step's start, for the torques u it will hold: the
// trigonometry of θ and the dynamics there, which are the integrator's first stage (θ̈, and the
// stage's contact power fᵀẊ and wall dissipation P_Be [W]).
struct StepStart {
  ArmTrig trig;
  Eigen::Vector2d qdd = Eigen::Vector2d::Zero();
  double contact_power = 0.0, wall_power = 0.0;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual PlantKind kind() const = 0;
  // New arm parameters, taking effect from the next step; the joint state is kept.
  virtual void setArm(const ArmParams& arm) = 0;
  // The arm at s, in the environment set last: set the environment first (a plant whose wall is a
  // body of its own puts an end effector found inside it on its face).
  virtual void reset(const JointState& s) = 0;
  virtual JointState state() const = 0;
  // The surroundings changed (wall moved, toggled, perturbation); a plant that models them with
  // bodies of its own rebuilds them here, and a rigid wall moved into the arm puts the end effector
  // on its face. advance() is always given the current environment too.
  virtual void setEnvironment(const Environment& /*env*/) {}
  // Advances over [t, t + h] with u held constant.
  virtual void advance(const Eigen::Vector2d& u, const Environment& env, double h) = 0;
  // The same, given the step's start as the caller evaluated it with the same formulas on the same
  // values (analyticStepStart), so a plant that would compute it again may take it instead, with
  // the same result. By default it is not used.
  virtual void advanceFrom(const Eigen::Vector2d& u, const Environment& env, double h,
                           const StepStart& /*start*/) {
    advance(u, env, h);
  }
  // The contact work and the wall's dissipation over the last advance(), from the integrator's
  // own stages (energy.h); invalid by default (the simulator then uses the step's ends).
  virtual StepWork lastStepWork() const { return {}; }
  // The end-effector forces at the current state (end effector at x moving at xd), as a force
  // sensor would read them. By default the shared environment model; a plant with a contact of
  // its own overrides it.
  virtual EndEffectorForces sense(const Environment& env, const Eigen::Vector2d& x,
                                  const Eigen::Vector2d& xd) const {
    return endEffectorForces(env, x, xd);
  }
};

}  // namespace implab
